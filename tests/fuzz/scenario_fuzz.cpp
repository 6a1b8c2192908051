// libFuzzer: arbitrary bytes as a training scenario file (tools/fuzz): JSON through
// ConfigNode into load_scenario, the building and the smoke model the game makes of it.
// The only answer to bad input is a ConfigError naming the file and field; any other
// exception, a crash or a hang is a finding.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "cave/core/config.hpp"
#include "fuzz_file.hpp"
#include "json_mutator.hpp"
#include "cave/training/building.hpp"
#include "cave/training/building_smoke.hpp"
#include "cave/training/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto file = cave::fuzz::write_input("scenario.json", data, size);  // load_scenario reads a file (it may extend another)
    try {
        const cave::training::Scenario s = cave::training::load_scenario(file);
        const cave::training::Building building(s);
        const cave::training::BuildingSmoke smoke(s, building);
        (void)smoke.total_hrr_kw();
    } catch (const cave::ConfigError&) {}
    return 0;
}

#ifdef CAVE_LIBFUZZER
// Structure-aware: the file stays JSON, one node changed (json_mutator.hpp).
extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);
extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size, unsigned seed) {
    return cave::fuzz::mutate_json(data, size, max_size, seed, LLVMFuzzerMutate);
}
#endif
