#pragma once
// Structure-aware mutation for the fuzz targets whose input is a JSON file (scenarios,
// display rigs, input maps, lens files, scenes): random bytes almost never get past the
// JSON parser, so most of a byte-level fuzzer's time would go on the parser's first error.
// This mutator parses the input, changes one node the way a careless or hostile author
// would -- a number pushed to an edge (negative, huge, past an int's range, a denormal), a
// string changed or swapped for another of the file's strings (so enum names and ids get
// tried in every field), a key deleted, duplicated under another of the file's key names,
// a node replaced by a node of another type -- and writes valid JSON again, so the loaders
// behind the parser are what gets explored. Input that does not parse goes to the byte
// mutator (libFuzzer's LLVMFuzzerMutate in a fuzz target), and so does one call in eight,
// so the parser's own error paths keep their share.
//
// Header-only and independent of libFuzzer: the byte mutator is a parameter, so the unit
// tests (tests/fuzz/mutator_test.cpp) drive it with their own.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace cave::fuzz {

namespace json_mutation {

using Json = nlohmann::json;

inline void collect(Json& node, std::vector<Json*>& nodes, std::vector<std::string>& keys, std::vector<std::string>& strings) {
    nodes.push_back(&node);
    if (node.is_object()) {
        for (auto it = node.begin(); it != node.end(); ++it) {
            keys.push_back(it.key());
            collect(it.value(), nodes, keys, strings);
        }
    } else if (node.is_array()) {
        for (Json& child : node) collect(child, nodes, keys, strings);
    } else if (node.is_string()) {
        strings.push_back(node.get<std::string>());
    }
}

// Edges a loader has to refuse or survive: signs, powers of two either side of the integer
// types, beyond int64, past a float's range, the smallest denormal.
inline Json edge_number(std::minstd_rand& rng, const Json& old) {
    static const double edges[] = {0.0,          -0.0,         -1.0,          1.0,          2.0,
                                   0.5,          255.0,        256.0,         65535.0,      65536.0,
                                   2147483647.0, 2147483648.0, -2147483649.0, 4294967296.0, 9007199254740993.0,
                                   1e18,         1e19,         3.5e38,        1e308,        -1e308,
                                   5e-324};
    const double v = old.is_number() ? old.get<double>() : 1.0;
    switch (rng() % 6) {
        case 0: return -v;
        case 1: return v * 2.0;
        case 2: return v / 3.0;
        case 3: return old.is_number_integer() ? Json(old.get<std::int64_t>() + 1) : Json(v + 1.0);
        case 4: return Json(static_cast<std::int64_t>(rng() % 2000) - 1000);
        default: {
            const double e = edges[rng() % std::size(edges)];
            // Integral edges also as JSON integers: a loader reads those through another path.
            if (std::abs(e) < 9.2e18 && e == static_cast<double>(static_cast<std::int64_t>(e)) && rng() % 2 == 0)
                return Json(static_cast<std::int64_t>(e));
            return Json(e);
        }
    }
}

template <typename ByteMutator>
std::string mutate_string(std::minstd_rand& rng, std::string s, const std::vector<std::string>& strings, ByteMutator& bytes) {
    switch (rng() % 5) {
        case 0: return strings.empty() ? s : strings[rng() % strings.size()];
        case 1: return "";
        case 2: return s + s;
        case 3: return std::string(rng() % 3 == 0 ? 4096 : 64, static_cast<char>('a' + rng() % 26));
        default: {
            std::vector<std::uint8_t> buf(s.begin(), s.end());
            buf.resize(s.size() + 16);
            const std::size_t n = bytes(buf.data(), s.size(), buf.size());
            return std::string(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(std::min(n, buf.size())));
        }
    }
}

// One change to `node`; `all` is every node of the document (for copies from elsewhere).
template <typename ByteMutator>
void mutate_node(std::minstd_rand& rng, Json& node, const std::vector<Json*>& all, const std::vector<std::string>& keys,
                 const std::vector<std::string>& strings, ByteMutator& bytes) {
    if (rng() % 6 == 0) {  // another type: a copy of another node, or a scalar of another kind
        switch (rng() % 5) {
            case 0: node = Json(*all[rng() % all.size()]); return;
            case 1: node = nullptr; return;
            case 2: node = Json::object(); return;
            case 3: node = Json::array({node}); return;
            default: node = rng() % 2 == 0; return;
        }
    }
    if (node.is_number()) {
        node = edge_number(rng, node);
    } else if (node.is_string()) {
        node = mutate_string(rng, node.get<std::string>(), strings, bytes);
    } else if (node.is_boolean()) {
        node = !node.get<bool>();
    } else if (node.is_object()) {
        if (!node.empty() && rng() % 3 == 0) {
            auto it = node.begin();
            std::advance(it, static_cast<std::ptrdiff_t>(rng() % node.size()));
            node.erase(it);
        } else if (!keys.empty()) {  // a key that exists somewhere in the file, with a value from elsewhere
            node[keys[rng() % keys.size()]] = Json(*all[rng() % all.size()]);
        }
    } else if (node.is_array()) {
        const std::size_t n = node.size();
        switch (rng() % 4) {
            case 0:
                if (n > 0) node.erase(static_cast<std::size_t>(rng() % n));
                break;
            case 1:
                if (n > 0) node.push_back(Json(node[rng() % n]));
                break;
            case 2: node.clear(); break;
            default:
                for (std::size_t i = 0, copies = 1 + rng() % 64; i < copies && n > 0; ++i) node.push_back(Json(node[n - 1]));
        }
    } else {  // null
        node = edge_number(rng, node);
    }
}

}  // namespace json_mutation

// Mutates the JSON document in data[0, size) in place (up to max_size bytes); returns the
// new size. `bytes(data, size, max_size) -> size` is the fallback byte mutator.
template <typename ByteMutator>
std::size_t mutate_json(std::uint8_t* data, std::size_t size, std::size_t max_size, unsigned seed, ByteMutator&& bytes) {
    using json_mutation::Json;
    std::minstd_rand rng(seed == 0 ? 1u : seed);
    if (rng() % 8 == 0) return bytes(data, size, max_size);
    Json doc = Json::parse(data, data + size, nullptr, false);
    if (doc.is_discarded()) return bytes(data, size, max_size);
    std::vector<Json*> nodes;
    std::vector<std::string> keys;
    std::vector<std::string> strings;
    json_mutation::collect(doc, nodes, keys, strings);
    const std::size_t changes = 1 + (rng() % 4 == 0 ? rng() % 3 : 0);
    for (std::size_t i = 0; i < changes; ++i) {
        // The nodes' addresses change once one is mutated: collect again after each change.
        if (i > 0) {
            nodes.clear(), keys.clear(), strings.clear();
            json_mutation::collect(doc, nodes, keys, strings);
        }
        json_mutation::mutate_node(rng, *nodes[rng() % nodes.size()], nodes, keys, strings, bytes);
    }
    const std::string text = doc.dump(rng() % 2 == 0 ? -1 : 2, ' ', false, Json::error_handler_t::replace);
    if (text.size() > max_size) return bytes(data, size, max_size);
    std::memcpy(data, text.data(), text.size());
    return text.size();
}

}  // namespace cave::fuzz
