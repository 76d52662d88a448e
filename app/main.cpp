// flythrough: ray-traced camera fly-through renderer. See README.md for usage.
#include "app/commands.h"
#include "app/process_memory.h"
#include "renderer/error.h"
#include "scenes/error.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

namespace {

// --portable and --embree-config, alike for render, verify and compare (app/device_config.h).
void add_device_options(CLI::App* command, app::DeviceOptions& d) {
  command->add_flag("--portable", d.portable,
                    "Portable checksums: Embree's kernels pinned to SSE2, so frames are the same bits on every x86-64 CPU "
                    "(also output.portable in the shot)");
  command->add_option("--embree-config", d.embree_config,
                      "Appended to the Embree device configuration, e.g. max_isa=avx2 to render as an AVX2 CPU would (tuning and testing)");
}

// "; did you mean "X"?" for the shortest of `names` that `word` begins, else the closest within
// a few edits, else "".
std::string suggestion(const std::string& word, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& n : names) {
    if (n.rfind(word, 0) == 0 && (best.empty() || best.rfind(word, 0) != 0 || n.size() < best.size())) best = n, best_d = 0;
    if (best_d == 0) continue;
    const std::size_t d = scenes::edit_distance(word, n);
    if (d < best_d) best_d = d, best = n;
  }
  return best.empty() ? "" : "; did you mean \"" + best + "\"?";
}

// An unknown subcommand or long option, with a suggestion: the message, or "" when all are known.
std::string unknown_word(CLI::App& cli, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return "";
  std::vector<std::string> commands;
  CLI::App* sub = nullptr;
  for (CLI::App* s : cli.get_subcommands([](CLI::App*) { return true; })) {
    commands.push_back(s->get_name());
    if (s->get_name() == argv[1]) sub = s;
  }
  if (!sub) return std::string("unknown command \"") + argv[1] + "\"" + suggestion(argv[1], commands) + " (see flythrough --help)";
  std::vector<std::string> options;
  for (const CLI::Option* o : sub->get_options()) {
    for (const std::string& n : o->get_lnames()) options.push_back("--" + n);
  }
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--") break;
    if (a.rfind("--", 0) != 0) continue;
    const std::string name = a.substr(0, a.find('='));
    if (std::find(options.begin(), options.end(), name) == options.end()) {
      return sub->get_name() + ": unknown option " + name + suggestion(name, options) + " (see flythrough " + sub->get_name() + " --help)";
    }
  }
  return "";
}

// CLI11's validator for a finite number (its Range lets NaN through).
const CLI::Validator kFinite(
    [](std::string& v) {
      double x = 0.0;
      const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
      return ec == std::errc() && end == v.data() + v.size() && std::isfinite(x) ? std::string() : std::string("expected a finite number");
    },
    "FINITE");

}  // namespace

int main(int argc, char** argv) {
  app::keep_freed_memory();
  CLI::App cli{"flythrough " FLYTHROUGH_VERSION ": ray-traced camera fly-throughs of 3D scenes, written as OpenEXR "
               "frame sequences.\nExit codes: 0 success, 1 rendering or file-system error, 2 bad command line or "
               "input file.",
               "flythrough"};
  cli.require_subcommand(1);
  cli.set_version_flag("--version", FLYTHROUGH_VERSION);

  app::RenderOptions render;
  std::string frames, shot_path, out_dir;
  CLI::App* r = cli.add_subcommand("render", "Render a shot's frames to EXR files (and a PNG contact sheet).");
  r->add_option("shot", shot_path,
                "Shot file (JSON, see the README), or a .gltf/.glb model to fly once around (framed from its bounds); "
                "omitted: the built-in default fly-through")
      ->check(CLI::ExistingFile);
  r->add_option("--frames", frames, "Frame range A-B (inclusive) or a single frame A; default: the shot's frames");
  r->add_option("--threads", render.threads, "Worker threads; 0 (default) uses every hardware thread")
      ->check(CLI::Range(0, 4096));
  r->add_option("--out", out_dir, "Output directory (overrides the shot's output.dir)");
  r->add_flag("--quiet,-q", render.quiet, "No progress or summary on stderr (the written paths still go to stdout)");
  r->add_flag("!--no-contact-sheet", render.contact_sheet,
              "Do not write contact_sheet.png (by default up to 12 evenly spaced frames of the range)");
  std::string resolution, integrator;
  int spp = 0;
  double fps = 0.0;
  r->add_option("--resolution", resolution, "Override output.resolution: WxH, e.g. 1280x720");
  r->add_option("--spp", spp, "Override output.spp: camera samples per pixel")->check(CLI::Range(1, 65536));
  r->add_option("--integrator", integrator, "Override output.integrator: preview (headlight, fast), direct, or path (path tracing)");
  r->add_option("--fps", fps, "Override output.fps: frames per second")->check(kFinite & CLI::Range(0.001, 1000.0));
  std::vector<std::string> aovs;
  r->add_option("--aovs", aovs, "Override output.aovs: comma-separated subset of depth,normal,albedo,id (channels Z, "
                                "N.X/Y/Z, albedo.R/G/B, id.object/id.material in the same EXR)")
      ->delimiter(',');
  std::string step_text, shard_text, log_json;
  r->add_option("--step", render.step, "Render every K-th frame of the range (A, A+K, ...)")->check(CLI::Range(1, 1000000));
  r->add_option("--shard", shard_text,
                "I/N: render only this process's share of the range (0 <= I < N; the i-th frame of the range goes to "
                "shard i mod N), e.g. one Slurm array task each; shards may share one output directory");
  r->add_flag("--resume", render.resume,
              "Keep frames already on disk that are complete (readable, checksum as in manifest.json); render the rest");
  r->add_flag("--overwrite", render.overwrite,
              "Replace frames of a different shot in the output directory (default: refuse, exit code 1)");
  r->add_option("--log-json", log_json,
                "Append one JSON line per frame (frame, file, status, time_s, samples, rays, checksum) to FILE; - is stdout");
  r->add_option("--tile-size", render.tile_size, "Renderer tile edge in pixels, a multiple of 4 (default 16); pixels do not depend on it")
      ->check(CLI::Range(4, 256) & CLI::Validator([](std::string& v) {
               // Both validators run on any text: parse without throwing (std::stoi would, on "abc" or 99999999999).
               int x = 0;
               const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
               return ec == std::errc() && end == v.data() + v.size() && x % 4 == 0 ? std::string() : std::string("must be a multiple of 4");
             }, "MULTIPLE OF 4"));
  add_device_options(r, render.device);

  app::ChecksumOptions checksum;
  CLI::App* c = cli.add_subcommand("checksum", "Print the canonical checksum of EXR frames: one line \"FILE  CHECKSUM\" each.");
  c->add_option("paths", checksum.paths, "EXR files, or directories (their *.exr files)")->required()->check(CLI::ExistingPath);

  app::VerifyOptions verify;
  std::string verify_shot, diff_dir;
  CLI::App* v = cli.add_subcommand("verify", "Check a manifest.json: render its frames again (or --files: re-read them) and "
                                               "report OK / MISMATCH / MISSING per frame; exit code 1 on any difference.");
  v->add_option("manifest", verify.manifest, "manifest.json written by render")->required()->check(CLI::ExistingFile);
  v->add_flag("--files", verify.files, "Compare the frame files with the manifest instead of rendering (mismatches are rendered to measure them)");
  v->add_option("--shot", verify_shot, "Shot file to render instead of the manifest's render.shot")->check(CLI::ExistingFile);
  v->add_option("--diff-dir", diff_dir, "Where difference images go (default: MANIFEST_DIR/verify-diff)");
  v->add_option("--threads", verify.threads, "Worker threads; 0 (default) uses every hardware thread")->check(CLI::Range(0, 4096));
  v->add_flag("--quiet,-q", verify.quiet, "No progress or summary on stderr");
  std::string against, junit, verify_log;
  v->add_option("--against", against, "Check the frames in DIR (named as in the manifest) instead of rendering: e.g. a CI render against a golden manifest");
  v->add_option("--max-abs-diff", verify.tolerance.max_abs_diff, "Tolerance: a frame passes (WITHIN) when no value differs by more than X")
      ->check(kFinite & CLI::NonNegativeNumber);
  v->add_option("--min-psnr", verify.tolerance.min_psnr_db, "Tolerance: a frame passes (WITHIN) when its PSNR over RGBA (peak 1) is at least DB")
      ->check(kFinite);
  v->add_option("--max-differing-fraction", verify.tolerance.max_differing_fraction,
                "Tolerance: a frame passes (WITHIN) when at most F of its values differ (needs a whole reference image)")
      ->check(kFinite & CLI::Range(0.0, 1.0));
  v->add_option("--junit", junit, "Write a JUnit XML report to FILE (one test case per frame)");
  v->add_option("--log-json", verify_log, "Write one JSON line per frame to FILE; - is stdout (the text report then goes to stderr)");
  add_device_options(v, verify.device);

  app::PosesOptions poses;
  std::string poses_shot;
  CLI::App* p = cli.add_subcommand("poses", "Print the camera pose of every frame (no rendering).");
  p->add_option("shot", poses_shot, "Shot file; omitted: the built-in default shot")->check(CLI::ExistingFile);
  p->add_option("--format", poses.format, "Output format: csv (default) or json")
      ->check(CLI::IsMember({"csv", "json"}));

  app::CompareOptions compare;
  std::string compare_shot, compare_frames, compare_out;
  CLI::App* cmp = cli.add_subcommand("compare", "Compare camera framing variants of one shot: contact sheet, metrics, plot.");
  cmp->add_option("shot", compare_shot, "Shot file, or a .gltf/.glb model (flown around as render MODEL does); omitted: the built-in default shot")
      ->check(CLI::ExistingFile);
  cmp->add_option("--framing", compare.framing,
                "Comma-separated variants VIEW[:PARAM][+UP]: VIEW shot, focus, secant[:METRES] or tangent; UP world, "
                "curve, frenet, rmf or shot (omitted: the shot's up). E.g. focus,secant:2.5,tangent+rmf,tangent+frenet")
      ->required();
  cmp->add_option("--frames", compare_frames, "Frame range A-B (inclusive) or a single frame A; default: the shot's frames");
  cmp->add_option("--samples", compare.samples, "Contact sheet columns: evenly spaced frames of the range (default 6)")
      ->check(CLI::Range(1, 64));
  cmp->add_option("--out", compare_out, "Output directory (default: <output.dir>/compare)");
  cmp->add_option("--cell-width", compare.cell_width, "Contact sheet cell width in pixels (default 240)")
      ->check(CLI::Range(16, 4096));
  cmp->add_option("--integrator", compare.integrator, "Integrator of the cells: preview (default), direct or path")
      ->check(CLI::IsMember({"preview", "direct", "path"}));
  cmp->add_option("--spp", compare.spp, "Camera samples per pixel of the cells (default 4)")->check(CLI::Range(1, 65536));
  cmp->add_option("--threads", compare.threads, "Worker threads; 0 (default) uses every hardware thread")
      ->check(CLI::Range(0, 4096));
  cmp->add_flag("--quiet,-q", compare.quiet, "No progress on stderr");
  add_device_options(cmp, compare.device);

  app::MorphOptions morph;
  std::string morph_a, morph_b, morph_lattice, morph_out;
  CLI::App* m = cli.add_subcommand("morph", "Morph image A into image B by a 2D free-form deformation: in-between EXR frames.");
  m->add_option("a", morph_a, "Start image (EXR)")->required()->check(CLI::ExistingFile);
  m->add_option("b", morph_b, "End image (EXR, the same size as A)")->required()->check(CLI::ExistingFile);
  m->add_option("--lattice", morph_lattice, "Lattice JSON: degree, start and end control points (see the README)")
      ->required()
      ->check(CLI::ExistingFile);
  m->add_option("--frames", morph.frames, "Number of frames, A and B included (default 9)")->check(CLI::Range(2, 100000));
  m->add_option("--out", morph_out, "Output directory (default out/morph)");
  m->add_option("--name", morph.name, "Frame file name with one run of '#' (default morph.####.exr)");
  m->add_option("--ease", morph.ease, "Schedule of t over the frames, for the lattice and the colours: linear (default) or sine")
      ->check(CLI::IsMember({"linear", "sine"}));
  m->add_option("--threads", morph.threads, "Worker threads; 0 (default) uses every hardware thread")->check(CLI::Range(0, 4096));
  m->add_flag("!--no-contact-sheet", morph.contact_sheet, "Do not write contact_sheet.png (up to 6 frames per row)");
  m->add_flag("--quiet,-q", morph.quiet, "No progress or summary on stderr (the written paths still go to stdout)");

  app::ExportOptions exp;
  std::string export_shot;
  CLI::App* x = cli.add_subcommand("export", "Write the shot's scene at one time, baked to world space, with its camera, as glTF (.glb/.gltf).");
  x->add_option("shot", export_shot, "Shot file; omitted: the built-in default shot")->check(CLI::ExistingFile);
  x->add_option("--time", exp.time, "Time in seconds (default 0)");
  x->add_option("--out", exp.out, "Output file, .glb or .gltf")->required();
  x->add_flag("--animation", exp.animation, "Add the camera path sampled at every frame as a glTF animation");

  if (const std::string unknown = unknown_word(cli, argc, argv); !unknown.empty()) {
    std::fprintf(stderr, "flythrough: %s\n", unknown.c_str());
    return app::kExitInput;
  }
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return cli.exit(e);  // --help, --version
    std::fprintf(stderr, "flythrough: %s (see flythrough --help)\n", e.what());
    return app::kExitInput;
  }

  // --frames TEXT into `out` (left alone when TEXT is empty); false, with the message, when malformed.
  const auto frames_option = [](const std::string& text, std::optional<std::pair<int, int>>& out) {
    if (text.empty()) return true;
    out = app::parse_frame_range(text);
    if (!out) std::fprintf(stderr, "flythrough: --frames: expected A-B or A with 0 <= A <= B <= 9999999, got \"%s\"\n", text.c_str());
    return out.has_value();
  };

  try {
    if (r->parsed()) {
      if (!shot_path.empty()) render.shot = shot_path;
      if (!out_dir.empty()) render.out_dir = out_dir;
      if (!resolution.empty()) {
        render.resolution = app::parse_resolution(resolution);
        if (!render.resolution) {
          std::fprintf(stderr, "flythrough: --resolution: expected WxH with 1 <= W, H <= 16384, got \"%s\"\n", resolution.c_str());
          return app::kExitInput;
        }
      }
      if (spp > 0) render.spp = spp;
      if (fps > 0.0) render.fps = fps;
      if (!integrator.empty()) render.integrator = integrator;
      if (!aovs.empty()) render.aovs = aovs;
      if (!shard_text.empty()) {
        const auto shard = app::parse_shard(shard_text);
        if (!shard) {
          std::fprintf(stderr, "flythrough: --shard: expected I/N with 0 <= I < N, got \"%s\"\n", shard_text.c_str());
          return app::kExitInput;
        }
        render.shard = *shard;
      }
      if (!log_json.empty()) render.log_json = log_json;
      if (!frames_option(frames, render.frames)) return app::kExitInput;
      return app::run_render(render);
    }
    if (cmp->parsed()) {
      if (!compare_shot.empty()) compare.shot = compare_shot;
      if (!compare_out.empty()) compare.out_dir = compare_out;
      if (!frames_option(compare_frames, compare.frames)) return app::kExitInput;
      return app::run_compare(compare);
    }
    if (c->parsed()) return app::run_checksum(checksum);
    if (v->parsed()) {
      if (!verify_shot.empty()) verify.shot = verify_shot;
      if (!diff_dir.empty()) verify.diff_dir = diff_dir;
      if (!against.empty()) verify.against = against;
      if (!junit.empty()) verify.junit = junit;
      if (!verify_log.empty()) verify.log_json = verify_log;
      if (verify.files && verify.against) {
        std::fprintf(stderr, "flythrough: verify: --files and --against exclude each other\n");
        return app::kExitInput;
      }
      return app::run_verify(verify);
    }
    if (x->parsed()) {
      if (!export_shot.empty()) exp.shot = export_shot;
      return app::run_export(exp);
    }
    if (m->parsed()) {
      morph.a = morph_a;
      morph.b = morph_b;
      morph.lattice = morph_lattice;
      if (!morph_out.empty()) morph.out_dir = morph_out;
      return app::run_morph(morph);
    }
    if (!poses_shot.empty()) poses.shot = poses_shot;
    return app::run_poses(poses);
  } catch (const scenes::InputError& e) {
    std::fprintf(stderr, "flythrough: %s\n", e.what());
    return app::kExitInput;
  } catch (const renderer::Error& e) {
    std::fprintf(stderr, "flythrough: %s\n", e.what());
    return app::kExitRuntime;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flythrough: error: %s\n", e.what());
    return app::kExitRuntime;
  }
}
