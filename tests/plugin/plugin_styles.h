#pragma once
// The styles jamvibplugin.so must provide: the plugin's specification, written here
// independently of the plugin's own registration table.
#include <array>

namespace {
const std::array<std::array<const char*, 2>, 3> kStyles = {
    {{"fix", "deform/cosine"}, {"compute", "contactorder/atom"}, {"compute", "nonaffine/atom"}}};
}  // namespace
