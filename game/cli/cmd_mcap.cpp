// `cave mcap`: tools for recordings. recover (a damaged file's recoverable part as a clean
// file), filter (some streams only), merge (two recordings of one session as one), cut (an
// interval that replays from its start); through mcap_rewrite.hpp.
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
       cave mcap cut IN.mcap OUT.mcap --from S [--to S] [--compression zstd|lz4|none]

recover  writes what a damaged recording still holds (a crash's truncated file, a chunk
         with a bad CRC: what `cave replay-info` reports as recovered) as a clean file,
         its chunks, summary and indexes written anew.
filter   keeps only the streams whose names match one of the globs (fnmatch: `*` also
         matches `/`), e.g. --streams 'wiimote.0/*,head.0/pose'. A live session's step log
         (session/steps) is always kept, rewritten to the streams kept.
merge    two recordings of one session (a second camera's recorder beside the session's)
         as one: every message of both in log-time order, A's streams then B's, A's step
         log. A stream both have is an error: filter it out of one first.
cut      the seconds from --from to --to (default: the end) as a recording of its own that
         replays from its start: each stream's last message before --from comes first (the
         state the devices were in), a session clock's times and a step log's steps count
         from --from, the step log keeps the steps in between (their input digests are not
         known, so a replay of the cut checks none). Seconds are the recording's session
         time (cave replay-info shows its length).

All keep the header, the schemas, the channels' metadata, the metadata records, the
attachments and every message's sequence, log and publish times. OUT must not be an input.

exit status: 0 written, 1 bad input (named in the message), 2 usage error.

options:
  --streams GLOBS       filter: the streams to keep, comma-separated
  --from S, --to S      cut: the interval, seconds of the recording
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
    const cli::Args args(argv, {{"streams", "compression", "from", "to"}, {"help"}, 4});
    if (args.flag("help")) {
        std::cout << mcap_usage;
        return 0;
    }
    const auto& p = args.positional();
    if (p.empty()) throw cli::UsageError("a tool is required: recover, filter, merge or cut (cave mcap --help)");
    const std::string& tool = p[0];
    if (tool != "recover" && tool != "filter" && tool != "merge" && tool != "cut")
        throw cli::UsageError("no mcap tool '" + tool + "' (there are: recover, filter, merge, cut)");
    if (tool == "merge") {
        if (p.size() != 4) throw cli::UsageError("cave mcap merge needs A.mcap, B.mcap and OUT.mcap");
        const McapReader a(p[1]), b(p[2]);
        print_result("merged", p[3], merge_recordings(a, b, p[3], compression_option(args)));
        return 0;
    }
    if (p.size() != 3) throw cli::UsageError("cave mcap " + tool + " needs IN.mcap and OUT.mcap");
    if (tool == "cut") {
        if (!args.value("from")) throw cli::UsageError("cave mcap cut needs --from S (seconds into the recording)");
        McapCutOptions cut;
        cut.from = seconds_to_ns(args.number_or("from", 0.0, 0.0, 1e7));
        if (args.value("to")) cut.to = seconds_to_ns(args.number_or("to", 0.0, 0.0, 1e7));
        cut.compression = compression_option(args);
        const McapReader in(p[1]);
        const McapCutResult r = cut_recording(in, p[2], cut);
        print_result("cut (" + r.clock + " clock, " + std::to_string(r.state_messages) + " streams' state carried in)", p[2], r.written);
        return 0;
    }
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
