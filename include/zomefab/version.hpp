#pragma once
namespace zomefab {
inline constexpr const char* kVersion = "0.1.0";
}
