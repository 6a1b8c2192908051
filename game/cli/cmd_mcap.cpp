// `cave mcap`: tools for recordings. recover (a damaged file's recoverable part as a clean
// file), filter (some streams only), merge (two recordings of one session as one); through
// rewrite_recording and merge_recordings (mcap_rewrite.hpp).
#include <fnmatch.h>

#include <iostream>

#include "cave/options/args.hpp"
#include "cave/record/mcap_rewrite.hpp"
#include "commands.hpp"

namespace cave {

namespace {

constexpr const char* mcap_usage = R"(usage: cave mcap recover IN.mcap OUT.mcap [--compression zstd|lz4|none]
       cave mcap filter IN.mcap OUT.mcap --streams GLOB[,GLOB...] [--compression zstd|lz4|none]
       cave mcap merge A.mcap B.mcap OUT.mcap [--compression zstd|lz4|none]

recover  writes what a damaged recording still holds (a crash's truncated file, a chunk
         with a bad CRC: what `cave replay-info` reports as recovered) as a clean file,
         its chunks, summary and indexes written anew.
filter   keeps only the streams whose names match one of the globs (fnmatch: `*` also
         matches `/`), e.g. --streams 'wiimote.0/*,head.0/pose'. A live session's step log
         (session/steps) is always kept, rewritten to the streams kept.
merge    two recordings of one session (a second camera's recorder beside the session's)
         as one: every message of both in log-time order, A's streams then B's, A's step
         log. A stream both have is an error: filter it out of one first.

All keep the header, the schemas, the channels' metadata, the metadata records, the
attachments and every message's sequence, log and publish times. OUT must not be an input.

exit status: 0 written, 1 bad input (named in the message), 2 usage error.

options:
  --streams GLOBS       filter: the streams to keep, comma-separated
  --compression C       zstd (default), lz4 or none
  -h, --help            this text
)";

Compression compression_option(const cli::Args& args) {
    const std::string c = args.value_or("compression", "zstd");
    if (const auto named = compression_named(c)) return *named;
    throw cli::UsageError("--compression expects zstd, lz4 or none, got '" + c + "'");
}

void print_result(const std::string& what, const std::string& out, const McapRewriteResult& r) {
    std::cout << out << ": " << what << ", " << r.channels << " streams, " << r.messages << " messages written";
    if (r.messages_dropped > 0) std::cout << " (" << r.messages_dropped << " of streams not kept left out)";
    std::cout << "\n";
}

}  // namespace

int cmd_mcap(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"streams", "compression"}, {"help"}, 4});
    if (args.flag("help")) {
        std::cout << mcap_usage;
        return 0;
    }
    const auto& p = args.positional();
    if (p.empty()) throw cli::UsageError("a tool is required: recover, filter or merge (cave mcap --help)");
    const std::string& tool = p[0];
    if (tool != "recover" && tool != "filter" && tool != "merge")
        throw cli::UsageError("no mcap tool '" + tool + "' (there are: recover, filter, merge)");
    if (tool == "merge") {
        if (p.size() != 4) throw cli::UsageError("cave mcap merge needs A.mcap, B.mcap and OUT.mcap");
        const McapReader a(p[1]), b(p[2]);
        print_result("merged", p[3], merge_recordings(a, b, p[3], compression_option(args)));
        return 0;
    }
    if (p.size() != 3) throw cli::UsageError("cave mcap " + tool + " needs IN.mcap and OUT.mcap");
    McapRewriteOptions options;
    options.compression = compression_option(args);
    if (tool == "filter") {
        const auto globs = cli::split_list(args.value_or("streams", ""));
        if (globs.empty()) throw cli::UsageError("cave mcap filter needs --streams GLOB[,GLOB...]");
        const McapReader in(p[1]);
        // Every glob must name something: a typo would otherwise write an empty recording.
        for (const std::string& g : globs) {
            bool any = false;
            for (const auto& [id, c] : in.channels()) any |= fnmatch(g.c_str(), c.topic.c_str(), 0) == 0;
            if (!any) throw RecordError(p[1] + ": --streams '" + g + "' matches no stream of the recording (cave replay-info lists them)");
        }
        options.keep = [&globs](const McapChannel& c) {
            for (const std::string& g : globs)
                if (fnmatch(g.c_str(), c.topic.c_str(), 0) == 0) return true;
            return false;
        };
        print_result("filtered", p[2], rewrite_recording(in, p[2], options));
        return 0;
    }
    const McapReader in(p[1]);
    if (!in.damage().empty()) {
        std::cout << p[1] << ": " << in.damage().size() << " damaged place" << (in.damage().size() == 1 ? "" : "s") << ":\n";
        for (const McapDamage& d : in.damage()) std::cout << "  at " << d.offset << ": " << d.what << "\n";
    }
    print_result(in.damage().empty() ? "written anew (the input was intact)" : "recovered", p[2], rewrite_recording(in, p[2], options));
    return 0;
}

}  // namespace cave
