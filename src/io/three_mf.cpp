// The assembled 3MF (pieces_io.hpp, assembled_3mf): every piece where it goes on the frame, one
// object and one colour each, written by lib3mf (the 3MF Consortium's library, Debian's
// lib3mf 1.8). lib3mf gives every object and build item a random UUID; they are set here from
// the piece's index instead, so that the same pieces give the same bytes.
#include "io/lib3mf_handle.hpp"
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "zomefab/picture.hpp"
#include "zomefab/pieces_io.hpp"

namespace zomefab {

namespace {

using lib3mf::Handle;

// A version-4-shaped UUID numbered by `n`: the build is 0, piece i's object 2i+1, its item 2i+2.
std::string fixed_uuid(std::size_t n) { return fmt::format("5a0e0fab-0000-4000-8000-{:012d}", n); }

}  // namespace

std::string assembled_3mf(const std::vector<PrintedPiece>& pieces) {
  using namespace NMR;
  PLib3MFModel* raw_model = nullptr;
  if (lib3mf_createmodel(&raw_model) != LIB3MF_OK) return {};
  const Handle<PLib3MFModel> model(raw_model);
  bool ok = lib3mf_model_setunit(model.get(), MODELUNIT_MILLIMETER) == LIB3MF_OK &&
            lib3mf_model_addmetadatautf8(model.get(), "Application", "ZomeFab") == LIB3MF_OK &&
            lib3mf_model_setbuilduuidutf8(model.get(), fixed_uuid(0).c_str()) == LIB3MF_OK;
  PLib3MFModelBaseMaterial* raw_materials = nullptr;
  ok = ok && lib3mf_model_addbasematerialgroup(model.get(), &raw_materials) == LIB3MF_OK;
  const Handle<PLib3MFModelBaseMaterial> materials(raw_materials);
  DWORD group = 0;
  ok = ok && lib3mf_basematerial_getresourceid(materials.get(), &group) == LIB3MF_OK;

  std::vector<MODELMESHVERTEX> vertices;
  std::vector<MODELMESHTRIANGLE> triangles;
  for (std::size_t i = 0; ok && i < pieces.size(); ++i) {
    const PrintedPiece& piece = pieces[i];
    const TriangleMesh& m = piece.assembled;
    const auto [r, g, b] = piece_colour(static_cast<int>(i));
    DWORD material = 0;
    ok = lib3mf_basematerial_addmaterialutf8(materials.get(), piece.name.c_str(), r, g, b, &material) == LIB3MF_OK &&
         lib3mf_basematerial_setdisplaycolorrgba(materials.get(), material, r, g, b, 255) == LIB3MF_OK;  // opaque
    PLib3MFModelMeshObject* raw_mesh = nullptr;
    ok = ok && lib3mf_model_addmeshobject(model.get(), &raw_mesh) == LIB3MF_OK;
    const Handle<PLib3MFModelMeshObject> mesh(raw_mesh);
    vertices.clear();
    for (const auto& v : m.vertices)
      vertices.push_back({{static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())}});
    // 3MF forbids triangles with a repeated or missing vertex: they are left out.
    triangles.clear();
    const auto n = static_cast<long long>(m.vertices.size());
    for (const auto& t : m.triangles)
      if (std::all_of(t.begin(), t.end(), [n](int v) { return v >= 0 && v < n; }) && t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
        triangles.push_back({{static_cast<DWORD>(t[0]), static_cast<DWORD>(t[1]), static_cast<DWORD>(t[2])}});
    ok = ok && lib3mf_object_setnameutf8(mesh.get(), piece.name.c_str()) == LIB3MF_OK &&
         lib3mf_object_setuuidutf8(mesh.get(), fixed_uuid(2 * i + 1).c_str()) == LIB3MF_OK &&
         lib3mf_meshobject_setgeometry(mesh.get(), vertices.data(), static_cast<DWORD>(vertices.size()), triangles.data(),
                                       static_cast<DWORD>(triangles.size())) == LIB3MF_OK;
    PLib3MFDefaultPropertyHandler* raw_property = nullptr;
    ok = ok && lib3mf_object_createdefaultpropertyhandler(mesh.get(), &raw_property) == LIB3MF_OK;
    const Handle<PLib3MFDefaultPropertyHandler> property(raw_property);
    ok = ok && lib3mf_defaultpropertyhandler_setbasematerial(property.get(), group, material) == LIB3MF_OK;
    PLib3MFModelBuildItem* raw_item = nullptr;
    ok = ok && lib3mf_model_addbuilditem(model.get(), mesh.get(), nullptr, &raw_item) == LIB3MF_OK;
    const Handle<PLib3MFModelBuildItem> item(raw_item);
    ok = ok && lib3mf_builditem_setuuidutf8(item.get(), fixed_uuid(2 * i + 2).c_str()) == LIB3MF_OK;
  }
  if (!ok) return {};
  PLib3MFModelWriter* raw_writer = nullptr;
  if (lib3mf_model_querywriter(model.get(), "3mf", &raw_writer) != LIB3MF_OK) return {};
  const Handle<PLib3MFModelWriter> writer(raw_writer);
  return zomefab::lib3mf::write_to_memory(writer.get()).value_or(std::string());
}

}  // namespace zomefab
