// The headers nearly every translation unit of the project parses: the standard library's
// containers and streams, nlohmann-json (through cave/core/config.hpp), GLM (through
// cave/core/math.hpp) and Vulkan's. Precompiled once (the cave_pch target) and reused by
// every target, so a cold build parses them once instead of in each of ~400 files. Only
// third-party and standard headers belong here: a project header in it would rebuild
// everything whenever it changes.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <unordered_map>
#include <variant>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>
#include <vulkan/vulkan.h>
