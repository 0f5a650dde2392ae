// segment: Gr2To on a local file, no server needed.

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <cstdio>
#include <iostream>

#include "clients/cli/cli.h"
#include "google/protobuf/text_format.h"
#include "server/gr2to/decode.h"
#include "server/gr2to/gr2to.h"
#include "server/gr2to/options.h"
#include "server/gr2to/render.h"
#include "server/gr2to/to_proto.h"

namespace hyselam::cli {
namespace {

namespace fs = std::filesystem;

// A one-shot segmentation spends much of its time faulting in fresh pages
// for its images (a few ms per MB on a VM). Freed image buffers stay in the
// heap for the next image instead of being unmapped, and the heap is
// backed by huge pages where the kernel gives them on request: one fault
// per 2 MB instead of 512.
void PrepareHeap() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  constexpr uintptr_t kPad = 64 << 20, kHuge = 2 << 20;
  mallopt(M_TOP_PAD, kPad);
  void* grow = malloc(1 << 20);  // the heap grows by the pad
  const uintptr_t top = reinterpret_cast<uintptr_t>(sbrk(0));
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(grow) + kHuge - 1) & ~(kHuge - 1);
  if (grow != nullptr && top > begin) {
    madvise(reinterpret_cast<void*>(begin), (top - begin) & ~(kHuge - 1), MADV_HUGEPAGE);
  }
  free(grow);
}

int Segment(Cli& cli, const Args& args) {
  PrepareHeap();
  const std::string& path = args.positional[0];
  gr2to::GridmapSource source;
  const std::string extension = fs::path(path).extension().string();
  if (extension == ".yaml" || extension == ".yml") {
    if (!ReadFile(path, &source.yaml)) return kFailed;
    auto yaml = gr2to::ParseRosMapYaml(source.yaml);
    if (!yaml.ok()) return cli.Fail(std::string(yaml.status().message()));
    const fs::path image = fs::path(yaml->image).is_absolute()
                               ? fs::path(yaml->image)
                               : fs::path(path).parent_path() / yaml->image;
    if (!ReadFile(image.string(), &source.data)) return kFailed;
  } else if (!ReadFile(path, &source.data)) {
    return kFailed;
  }
  if (auto resolution = args.Option("resolution")) {
    if (!ParseDouble(*resolution, "--resolution", &source.resolution)) return kUsage;
    if (!(source.resolution > 0)) return cli.Fail("--resolution must be > 0");
  }
  const auto labels_path = args.Option("labels");
  const auto render_path = args.Option("render");
  const bool json = cli.json() || args.Flag("json");
  config::Gr2ToOptions given;
  if (auto text = args.Option("options")) {
    if (!google::protobuf::TextFormat::ParseFromString(*text, &given)) {
      return cli.Fail("--options must be Gr2ToOptions fields in text format, e.g. "
                      "\"door_max: 2.2\"");
    }
  }
  const config::Gr2ToOptions options = gr2to::WithDefaults(given);
  auto decoded = gr2to::DecodeGridmap(source, options);
  if (!decoded.ok()) return cli.Fail(std::string(decoded.status().message()));

  // Only what was asked for: labels alone need neither walls nor Voronoi.
  gr2to::Wanted wanted;
  wanted.walls = json || render_path.has_value();
  wanted.voronoi = args.Flag("voronoi") || json;
  auto result = gr2to::Segment(decoded->grid, options, wanted);
  if (!result.ok()) return cli.Fail(std::string(result.status().message()));

  if (args.Flag("timing")) {
    for (const auto& [stage, seconds] : result->timings) {
      std::fprintf(stderr, "%-10s %7.1f ms\n", stage.c_str(), 1000 * seconds);
    }
  }
  if (labels_path) {
    if (!WriteFile(*labels_path, gr2to::EncodePng(result->regions))) return kFailed;
  }
  if (render_path) {
    const cv::Mat picture =
        gr2to::Render(gr2to::RenderInputOf(decoded->grid, *result, args.Flag("voronoi"),
                                            args.Flag("cuts")));
    if (!WriteFile(*render_path, gr2to::EncodePng(picture))) return kFailed;
  }
  if (json) {
    cli.PrintJson(gr2to::ToTopologyProto(*result, false));
  } else if (!labels_path && !render_path) {
    int corridors = 0;
    for (const gr2to::Place& place : result->places) corridors += place.corridor;
    std::cout << result->places.size() << " places (" << corridors << " corridors), "
              << result->doors.size() << " doors\n";
  }
  return kOk;
}

const RegisterCommand kCommands[] = {
    RegisterCommand({"segment",
                     "FILE [--resolution R] [--labels OUT.png] [--render OUT.png] [--json] "
                     "[--voronoi] [--options TEXT]",
                     "turn a gridmap file into places and doors (offline)", 1, 1,
                     {"resolution", "labels", "render", "options"}, {"json", "voronoi", "timing", "cuts"}, Segment, true}),
};

}  // namespace
}  // namespace hyselam::cli
