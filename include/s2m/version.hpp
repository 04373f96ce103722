#pragma once
#define S2M_VERSION_MAJOR 0
#define S2M_VERSION_MINOR 1
#define S2M_VERSION_PATCH 0
namespace s2m {
inline constexpr const char* version_string = "0.1.0";
}
