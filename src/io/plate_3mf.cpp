// Plate 3MFs (plates.hpp): written and read by lib3mf. Each piece is an object whose vertices
// are centred on its box, placed by its build item's translation, as PrusaSlicer writes its own
// projects (it takes a build item's transform as the instance's place on the bed). The slicer's
// settings travel as the attachment Metadata/Slic3r_PE.config, the file PrusaSlicer itself puts
// in a project and reads back (slicers.md, checked).
#include "io/lib3mf_handle.hpp"
#include "io/markup_escape.hpp"
#include <fmt/format.h>

#include <algorithm>
#include <memory>

#include "zomefab/plates.hpp"

namespace zomefab {

namespace {

using lib3mf::Handle;

std::string fixed_uuid(std::size_t n) { return fmt::format("5a0e0fab-0000-4000-8001-{:012d}", n); }

constexpr const char* kConfigPath = "/Metadata/Slic3r_PE.config";
constexpr const char* kModelConfigPath = "/Metadata/Slic3r_PE_model.config";
constexpr const char* kConfigRelationship = "http://schemas.slic3r.org/3mf/2017/06/config";

}  // namespace

Result<std::string> plate_3mf(const std::vector<std::pair<std::string, TriangleMesh>>& placed, const std::string& prusaslicer_config,
                              const std::vector<ObjectSettings>& object_settings) {
  if (!object_settings.empty() && object_settings.size() != placed.size())
    return make_error(ErrorCode::kInvalidArgument, fmt::format("plate 3MF: {} object settings for {} objects", object_settings.size(), placed.size()));
  using namespace NMR;
  const auto failed = [](const char* step) { return make_error(ErrorCode::kInternal, fmt::format("plate 3MF: lib3mf failed to {}", step)); };
  PLib3MFModel* raw_model = nullptr;
  if (lib3mf_createmodel(&raw_model) != LIB3MF_OK) return failed("create a model");
  const Handle<PLib3MFModel> model(raw_model);
  if (lib3mf_model_setunit(model.get(), MODELUNIT_MILLIMETER) != LIB3MF_OK ||
      lib3mf_model_addmetadatautf8(model.get(), "Application", "ZomeFab") != LIB3MF_OK ||
      lib3mf_model_setbuilduuidutf8(model.get(), fixed_uuid(0).c_str()) != LIB3MF_OK)
    return failed("set the model's unit and metadata");
  std::vector<MODELMESHVERTEX> vertices;
  std::vector<MODELMESHTRIANGLE> triangles;
  // PrusaSlicer's per-object settings: each object by its resource id (lib3mf numbers the
  // objects 1, 2, ... in the order added) with its triangles as one volume; an object listed
  // without a volume would load empty.
  const bool per_object = std::any_of(object_settings.begin(), object_settings.end(), [](const ObjectSettings& o) { return !o.empty(); });
  std::string model_config = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<config>\n";
  for (std::size_t i = 0; i < placed.size(); ++i) {
    const auto& [name, m] = placed[i];
    Eigen::AlignedBox3d box;
    for (const auto& v : m.vertices) box.extend(v);
    const Eigen::Vector3d centre = box.center();
    vertices.clear();
    for (const auto& v : m.vertices) {
      const Eigen::Vector3d p = v - centre;
      vertices.push_back({{static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())}});
    }
    triangles.clear();
    const auto n = static_cast<long long>(m.vertices.size());
    for (const auto& t : m.triangles)
      if (std::all_of(t.begin(), t.end(), [n](int v) { return v >= 0 && v < n; }) && t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
        triangles.push_back({{static_cast<DWORD>(t[0]), static_cast<DWORD>(t[1]), static_cast<DWORD>(t[2])}});
    if (per_object) {
      model_config += fmt::format(" <object id=\"{}\" instances_count=\"1\">\n  <metadata type=\"object\" key=\"name\" value=\"{}\"/>\n", i + 1,
                                  markup_escaped(name));
      for (const auto& [key, value] : object_settings[i])
        model_config += fmt::format("  <metadata type=\"object\" key=\"{}\" value=\"{}\"/>\n", markup_escaped(key), markup_escaped(value));
      model_config += fmt::format("  <volume firstid=\"0\" lastid=\"{}\">\n   <metadata type=\"volume\" key=\"name\" value=\"{}\"/>\n  </volume>\n </object>\n",
                                  triangles.size() - 1, markup_escaped(name));
    }
    PLib3MFModelMeshObject* raw_mesh = nullptr;
    if (lib3mf_model_addmeshobject(model.get(), &raw_mesh) != LIB3MF_OK) return failed("add an object");
    const Handle<PLib3MFModelMeshObject> mesh(raw_mesh);
    if (lib3mf_object_setnameutf8(mesh.get(), name.c_str()) != LIB3MF_OK ||
        lib3mf_object_setuuidutf8(mesh.get(), fixed_uuid(2 * i + 1).c_str()) != LIB3MF_OK ||
        lib3mf_meshobject_setgeometry(mesh.get(), vertices.data(), static_cast<DWORD>(vertices.size()), triangles.data(),
                                      static_cast<DWORD>(triangles.size())) != LIB3MF_OK)
      return failed("set an object's mesh");
    MODELTRANSFORM place{};
    for (int r = 0; r < 3; ++r) {
      place.m_fFields[r][r] = 1.0f;
      place.m_fFields[r][3] = static_cast<float>(centre[r]);
    }
    PLib3MFModelBuildItem* raw_item = nullptr;
    if (lib3mf_model_addbuilditem(model.get(), mesh.get(), &place, &raw_item) != LIB3MF_OK) return failed("add a build item");
    const Handle<PLib3MFModelBuildItem> item(raw_item);
    if (lib3mf_builditem_setuuidutf8(item.get(), fixed_uuid(2 * i + 2).c_str()) != LIB3MF_OK) return failed("number a build item");
  }
  if (!prusaslicer_config.empty()) {
    PLib3MFModelAttachment* raw_attachment = nullptr;
    std::string path = kConfigPath, relationship = kConfigRelationship;
    if (lib3mf_model_addattachmentutf8(model.get(), path.data(), relationship.data(), &raw_attachment) != LIB3MF_OK)
      return failed("add the settings");
    const Handle<PLib3MFModelAttachment> attachment(raw_attachment);
    std::string bytes = prusaslicer_config;
    if (lib3mf_attachment_readfrombuffer(attachment.get(), reinterpret_cast<BYTE*>(bytes.data()), bytes.size()) != LIB3MF_OK)
      return failed("store the settings");
  }
  if (per_object) {
    model_config += "</config>\n";
    PLib3MFModelAttachment* raw_attachment = nullptr;
    std::string path = kModelConfigPath, relationship = kConfigRelationship;
    if (lib3mf_model_addattachmentutf8(model.get(), path.data(), relationship.data(), &raw_attachment) != LIB3MF_OK)
      return failed("add the objects' settings");
    const Handle<PLib3MFModelAttachment> attachment(raw_attachment);
    if (lib3mf_attachment_readfrombuffer(attachment.get(), reinterpret_cast<BYTE*>(model_config.data()), model_config.size()) != LIB3MF_OK)
      return failed("store the objects' settings");
  }
  PLib3MFModelWriter* raw_writer = nullptr;
  if (lib3mf_model_querywriter(model.get(), "3mf", &raw_writer) != LIB3MF_OK) return failed("make a writer");
  const Handle<PLib3MFModelWriter> writer(raw_writer);
  auto out = zomefab::lib3mf::write_to_memory(writer.get());
  if (!out) return failed("write the file");
  return std::move(*out);
}

Result<std::vector<std::pair<std::string, TriangleMesh>>> read_3mf_objects(const std::string& bytes) {
  using namespace NMR;
  const auto failed = [](const char* step) { return make_error(ErrorCode::kFormat, fmt::format("3MF: {}", step)); };
  PLib3MFModel* raw_model = nullptr;
  if (lib3mf_createmodel(&raw_model) != LIB3MF_OK) return failed("lib3mf could not start");
  const Handle<PLib3MFModel> model(raw_model);
  PLib3MFModelReader* raw_reader = nullptr;
  if (lib3mf_model_queryreader(model.get(), "3mf", &raw_reader) != LIB3MF_OK) return failed("lib3mf has no reader");
  const Handle<PLib3MFModelReader> reader(raw_reader);
  std::string copy = bytes;
  if (lib3mf_reader_readfrombuffer(reader.get(), reinterpret_cast<BYTE*>(copy.data()), copy.size()) != LIB3MF_OK)
    return failed("not a 3MF file lib3mf can read");
  PLib3MFModelBuildItemIterator* raw_items = nullptr;
  if (lib3mf_model_getbuilditems(model.get(), &raw_items) != LIB3MF_OK) return failed("no build items");
  const Handle<PLib3MFModelBuildItemIterator> items(raw_items);
  std::vector<std::pair<std::string, TriangleMesh>> objects;
  BOOL has_next = false;
  while (lib3mf_builditemiterator_movenext(items.get(), &has_next) == LIB3MF_OK && has_next) {
    PLib3MFModelBuildItem* raw_item = nullptr;
    if (lib3mf_builditemiterator_getcurrent(items.get(), &raw_item) != LIB3MF_OK) return failed("a build item cannot be read");
    const Handle<PLib3MFModelBuildItem> item(raw_item);
    PLib3MFModelObjectResource* raw_object = nullptr;
    if (lib3mf_builditem_getobjectresource(item.get(), &raw_object) != LIB3MF_OK) return failed("a build item has no object");
    const Handle<PLib3MFModelObjectResource> object(raw_object);
    BOOL is_mesh = false;
    if (lib3mf_object_ismeshobject(object.get(), &is_mesh) != LIB3MF_OK || !is_mesh) return failed("a build item is not a mesh object");
    ULONG needed = 0;
    lib3mf_object_getnameutf8(object.get(), nullptr, 0, &needed);
    std::string name(needed, '\0');
    if (needed > 0) lib3mf_object_getnameutf8(object.get(), name.data(), needed + 1, &needed);
    while (!name.empty() && name.back() == '\0') name.pop_back();
    auto* mesh = static_cast<PLib3MFModelMeshObject*>(object.get());
    DWORD nv = 0, nt = 0;
    if (lib3mf_meshobject_getvertexcount(mesh, &nv) != LIB3MF_OK || lib3mf_meshobject_gettrianglecount(mesh, &nt) != LIB3MF_OK)
      return failed("an object's mesh cannot be read");
    std::vector<MODELMESHVERTEX> v(nv);
    std::vector<MODELMESHTRIANGLE> t(nt);
    if ((nv && lib3mf_meshobject_getvertices(mesh, v.data(), nv, nullptr) != LIB3MF_OK) ||
        (nt && lib3mf_meshobject_gettriangleindices(mesh, t.data(), nt, nullptr) != LIB3MF_OK))
      return failed("an object's mesh cannot be read");
    MODELTRANSFORM place{};
    BOOL has_transform = false;
    lib3mf_builditem_hasobjecttransform(item.get(), &has_transform);
    if (has_transform) lib3mf_builditem_getobjecttransform(item.get(), &place);
    else
      for (int r = 0; r < 3; ++r) place.m_fFields[r][r] = 1.0f;
    TriangleMesh m;
    for (const auto& p : v) {
      Eigen::Vector3d q;
      for (int r = 0; r < 3; ++r)
        q[r] = place.m_fFields[r][0] * p.m_fPosition[0] + place.m_fFields[r][1] * p.m_fPosition[1] + place.m_fFields[r][2] * p.m_fPosition[2] +
               place.m_fFields[r][3];
      m.vertices.push_back(q);
    }
    for (const auto& f : t)
      m.triangles.push_back({static_cast<int>(f.m_nIndices[0]), static_cast<int>(f.m_nIndices[1]), static_cast<int>(f.m_nIndices[2])});
    objects.emplace_back(std::move(name), std::move(m));
  }
  return objects;
}

}  // namespace zomefab
