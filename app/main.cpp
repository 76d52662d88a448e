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
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace {

// --portable and --embree-config, alike for render, verify and compare (app/device_config.h).
// --threads N for every command that renders: 0 (all hardware threads) up to 4096.
void add_threads_option(CLI::App* command, int& threads) {
  command->add_option("--threads", threads, "Worker threads; 0 (default) uses every hardware thread")->check(CLI::Range(0, 4096));
}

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

// The scenes::InputError of a malformed option value: "OPTION: expected WHAT, got "TEXT"" (the
// text clipped as in every message).
[[noreturn]] void bad_option(const std::string& option, const std::string& expected, const std::string& text) {
  throw scenes::InputError(option, "", "expected " + expected + ", got \"" + scenes::clip_for_message(text) + "\"");
}

// --frames TEXT into `out` (left alone when TEXT is empty); an InputError when malformed.
void frames_option(const std::string& text, std::optional<std::pair<int, int>>& out) {
  if (text.empty()) return;
  out = app::parse_frame_range(text);
  if (!out) bad_option("--frames", "A-B or A with 0 <= A <= B <= 9999999", text);
}

// One subcommand: its CLI11 app, and what runs it once parsed (turning the option texts into
// the command's options first; a malformed one throws scenes::InputError, which run_parsed
// prints as one line with kExitInput).
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

// CLI11's validator for a tile edge: a multiple of 4, parsed without throwing (std::stoi would,
// on "abc" or 99999999999).
const CLI::Validator kMultipleOf4(
    [](std::string& v) {
      int x = 0;
      const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
      return ec == std::errc() && end == v.data() + v.size() && x % 4 == 0 ? std::string() : std::string("must be a multiple of 4");
    },
    "MULTIPLE OF 4");

struct RenderTexts {
  app::RenderOptions o;
  std::string frames, shot, out, resolution, integrator, shard, log_json;
  int spp = 0;
  double fps = 0.0;
  std::vector<std::string> aovs;
};

void add_render_options(CLI::App* r, RenderTexts& t) {
  r->add_option("shot", t.shot,
                "Shot file (JSON, see the README), or a .gltf/.glb model to fly once around (framed from its bounds); "
                "omitted: the built-in default fly-through")
      ->check(CLI::ExistingFile);
  r->add_option("--frames", t.frames, "Frame range A-B (inclusive) or a single frame A; default: the shot's frames");
  add_threads_option(r, t.o.threads);
  r->add_option("--out", t.out, "Output directory (overrides the shot's output.dir)");
  r->add_flag("--quiet,-q", t.o.quiet, "No progress or summary on stderr (the written paths still go to stdout)");
  r->add_flag("!--no-contact-sheet", t.o.contact_sheet, "Do not write contact_sheet.png (by default up to 12 evenly spaced frames of the range)");
  r->add_flag("!--no-path-check", t.o.path_check,
              "Do not check the camera path against the scene before rendering (by default one warning names the frames that pass "
              "through or are inside geometry; see `flythrough plan`)");
  r->add_option("--resolution", t.resolution, "Override output.resolution: WxH, e.g. 1280x720");
  r->add_option("--spp", t.spp, "Override output.spp: camera samples per pixel")->check(CLI::Range(1, 65536));
  r->add_option("--integrator", t.integrator, "Override output.integrator: preview (headlight, fast), direct, or path (path tracing)");
  r->add_option("--fps", t.fps, "Override output.fps: frames per second")->check(kFinite & CLI::Range(0.001, 1000.0));
  r->add_option("--aovs", t.aovs, "Override output.aovs: comma-separated subset of depth,normal,albedo,id (channels Z, "
                                  "N.X/Y/Z, albedo.R/G/B, id.object/id.material in the same EXR)")
      ->delimiter(',');
  r->add_option("--step", t.o.step, "Render every K-th frame of the range (A, A+K, ...)")->check(CLI::Range(1, 1000000));
  r->add_option("--shard", t.shard,
                "I/N: render only this process's share of the range (0 <= I < N; the i-th frame of the range goes to "
                "shard i mod N), e.g. one Slurm array task each; shards may share one output directory");
  r->add_flag("--resume", t.o.resume, "Keep frames already on disk that are complete (readable, checksum as in manifest.json); render the rest");
  r->add_flag("--overwrite", t.o.overwrite, "Replace frames of a different shot in the output directory (default: refuse, exit code 1)");
  r->add_option("--log-json", t.log_json, "Append one JSON line per frame (frame, file, status, time_s, samples, rays, checksum) to FILE; - is stdout");
  r->add_option("--tile-size", t.o.tile_size, "Renderer tile edge in pixels, a multiple of 4 (default 16); pixels do not depend on it")
      ->check(CLI::Range(4, 256) & kMultipleOf4);
  add_device_options(r, t.o.device);
}

int run_render_command(RenderTexts& t) {
  app::RenderOptions& o = t.o;
  if (!t.shot.empty()) o.shot = t.shot;
  if (!t.out.empty()) o.out_dir = t.out;
  if (!t.resolution.empty() && !(o.resolution = app::parse_resolution(t.resolution))) {
    bad_option("--resolution", "WxH with 1 <= W, H <= 16384", t.resolution);
  }
  if (t.spp > 0) o.spp = t.spp;
  if (t.fps > 0.0) o.fps = t.fps;
  if (!t.integrator.empty()) o.integrator = t.integrator;
  if (!t.aovs.empty()) o.aovs = t.aovs;
  if (!t.shard.empty()) {
    const auto shard = app::parse_shard(t.shard);
    if (!shard) bad_option("--shard", "I/N with 0 <= I < N", t.shard);
    o.shard = *shard;
  }
  if (!t.log_json.empty()) o.log_json = t.log_json;
  frames_option(t.frames, o.frames);
  return app::run_render(o);
}

Command add_render(CLI::App& cli) {
  auto t = std::make_shared<RenderTexts>();
  CLI::App* r = cli.add_subcommand("render", "Render a shot's frames to EXR files (and a PNG contact sheet).");
  add_render_options(r, *t);
  return {r, [t] { return run_render_command(*t); }};
}

Command add_checksum(CLI::App& cli) {
  auto o = std::make_shared<app::ChecksumOptions>();
  CLI::App* c = cli.add_subcommand("checksum", "Print the canonical checksum of EXR frames: one line \"FILE  CHECKSUM\" each.");
  c->add_option("paths", o->paths, "EXR files, or directories (their *.exr files)")->required()->check(CLI::ExistingPath);
  return {c, [o] { return app::run_checksum(*o); }};
}

struct VerifyTexts {
  app::VerifyOptions o;
  std::string shot, diff_dir, against, junit, log_json;
};

void add_verify_options(CLI::App* v, VerifyTexts& t) {
  app::VerifyOptions& o = t.o;
  v->add_option("manifest", o.manifest, "manifest.json written by render")->required()->check(CLI::ExistingFile);
  v->add_flag("--files", o.files, "Compare the frame files with the manifest instead of rendering (mismatches are rendered to measure them)");
  v->add_option("--shot", t.shot, "Shot file to render instead of the manifest's render.shot")->check(CLI::ExistingFile);
  v->add_option("--diff-dir", t.diff_dir, "Where difference images go (default: MANIFEST_DIR/verify-diff)");
  add_threads_option(v, o.threads);
  v->add_flag("--quiet,-q", o.quiet, "No progress or summary on stderr");
  v->add_option("--against", t.against, "Check the frames in DIR (named as in the manifest) instead of rendering: e.g. a CI render against a golden manifest");
  v->add_option("--max-abs-diff", o.tolerance.max_abs_diff, "Tolerance: a frame passes (WITHIN) when no value differs by more than X")
      ->check(kFinite & CLI::NonNegativeNumber);
  v->add_option("--min-psnr", o.tolerance.min_psnr_db, "Tolerance: a frame passes (WITHIN) when its PSNR over RGBA (peak 1) is at least DB")
      ->check(kFinite);
  v->add_option("--max-differing-fraction", o.tolerance.max_differing_fraction,
                "Tolerance: a frame passes (WITHIN) when at most F of its values differ (needs a whole reference image)")
      ->check(kFinite & CLI::Range(0.0, 1.0));
  v->add_option("--junit", t.junit, "Write a JUnit XML report to FILE (one test case per frame)");
  v->add_option("--log-json", t.log_json, "Write one JSON line per frame to FILE; - is stdout (the text report then goes to stderr)");
  add_device_options(v, o.device);
}

int run_verify_command(VerifyTexts& t) {
  app::VerifyOptions& o = t.o;
  if (!t.shot.empty()) o.shot = t.shot;
  if (!t.diff_dir.empty()) o.diff_dir = t.diff_dir;
  if (!t.against.empty()) o.against = t.against;
  if (!t.junit.empty()) o.junit = t.junit;
  if (!t.log_json.empty()) o.log_json = t.log_json;
  if (o.files && o.against) throw scenes::InputError("verify", "", "--files and --against exclude each other");
  return app::run_verify(o);
}

Command add_verify(CLI::App& cli) {
  auto t = std::make_shared<VerifyTexts>();
  CLI::App* v = cli.add_subcommand("verify", "Check a manifest.json: render its frames again (or --files: re-read them) and "
                                               "report OK / MISMATCH / MISSING per frame; exit code 1 on any difference.");
  add_verify_options(v, *t);
  return {v, [t] { return run_verify_command(*t); }};
}

Command add_poses(CLI::App& cli) {
  auto o = std::make_shared<app::PosesOptions>();
  auto shot = std::make_shared<std::string>();
  CLI::App* p = cli.add_subcommand("poses", "Print the camera pose of every frame (no rendering).");
  p->add_option("shot", *shot, "Shot file, or a .gltf/.glb model (flown around as render MODEL does); omitted: the built-in default shot")
      ->check(CLI::ExistingFile);
  p->add_option("--format", o->format, "Output format: csv (default) or json")->check(CLI::IsMember({"csv", "json"}));
  p->add_flag("--clearance", o->clearance,
              "Add the path check's columns: clearance (metres to the nearest surface), inside and through (the path to the next "
              "frame meets a surface); loads the scene");
  return {p, [o, shot] {
            if (!shot->empty()) o->shot = *shot;
            return app::run_poses(*o);
          }};
}

Command add_plan(CLI::App& cli) {
  struct Texts {
    app::PlanOptions o;
    std::string shot, out, size;
  };
  auto t = std::make_shared<Texts>();
  CLI::App* p = cli.add_subcommand("plan", "Draw the shot's camera path over an orthographic view of the scene and check it against the geometry (no frames rendered).");
  p->add_option("shot", t->shot, "Shot file, or a .gltf/.glb model (flown around as render MODEL does); omitted: the built-in default shot")
      ->check(CLI::ExistingFile);
  p->add_option("--out", t->out, "Plan image, .png or .exr (default: <output.dir>/plan.png)");
  p->add_option("--size", t->size, "Image size WxH in pixels, 16 to 16384 a side (default 1280x960)");
  p->add_option("--view", t->o.view, "top (default: looking down, north up), front (looking down -z) or side (looking down -x)")
      ->check(CLI::IsMember({"top", "front", "side"}));
  p->add_option("--every", t->o.every, "Frames between view glyphs (default: about 24 glyphs over the shot)")->check(CLI::Range(1, 1000000));
  add_threads_option(p, t->o.threads);
  return {p, [t] {
            if (!t->shot.empty()) t->o.shot = t->shot;
            if (!t->out.empty()) t->o.out = t->out;
            if (!t->size.empty()) {
              const auto size = app::parse_resolution(t->size);
              if (!size || size->first < 16 || size->second < 16) bad_option("--size", "WxH with 16 <= W, H <= 16384", t->size);
              t->o.size = *size;
            }
            return app::run_plan(t->o);
          }};
}

Command add_compare(CLI::App& cli) {
  struct Texts {
    app::CompareOptions o;
    std::string shot, frames, out;
  };
  auto t = std::make_shared<Texts>();
  app::CompareOptions& o = t->o;
  CLI::App* cmp = cli.add_subcommand("compare", "Compare camera framing variants of one shot: contact sheet, metrics, plot.");
  cmp->add_option("shot", t->shot, "Shot file, or a .gltf/.glb model (flown around as render MODEL does); omitted: the built-in default shot")
      ->check(CLI::ExistingFile);
  cmp->add_option("--framing", o.framing,
                  "Comma-separated variants VIEW[:PARAM][+UP]: VIEW shot, focus, secant[:METRES], tangent or compose[:X/Y]; UP world, "
                  "curve, frenet, rmf or shot (omitted: the shot's up). E.g. focus,secant:2.5,tangent+rmf,compose:-0.333/0.333")
      ->required();
  cmp->add_option("--frames", t->frames, "Frame range A-B (inclusive) or a single frame A; default: the shot's frames");
  cmp->add_option("--samples", o.samples, "Contact sheet columns: evenly spaced frames of the range (default 6)")->check(CLI::Range(1, 64));
  cmp->add_option("--out", t->out, "Output directory (default: <output.dir>/compare)");
  cmp->add_option("--cell-width", o.cell_width, "Contact sheet cell width in pixels (default 240)")->check(CLI::Range(16, 4096));
  cmp->add_option("--integrator", o.integrator, "Integrator of the cells: preview (default), direct or path")
      ->check(CLI::IsMember({"preview", "direct", "path"}));
  cmp->add_option("--spp", o.spp, "Camera samples per pixel of the cells (default 4)")->check(CLI::Range(1, 65536));
  add_threads_option(cmp, o.threads);
  cmp->add_flag("--quiet,-q", o.quiet, "No progress on stderr");
  cmp->add_flag("--plan", o.plan, "Also write plan_<variant>.png per variant: the top view of the path with that variant's views, targets and up (see flythrough plan)");
  add_device_options(cmp, o.device);
  return {cmp, [t] {
            if (!t->shot.empty()) t->o.shot = t->shot;
            if (!t->out.empty()) t->o.out_dir = t->out;
            frames_option(t->frames, t->o.frames);
            return app::run_compare(t->o);
          }};
}

Command add_morph(CLI::App& cli) {
  struct Texts {
    app::MorphOptions o;
    std::string a, b, lattice, out;
  };
  auto t = std::make_shared<Texts>();
  app::MorphOptions& o = t->o;
  CLI::App* m = cli.add_subcommand("morph", "Morph image A into image B by a 2D free-form deformation: in-between EXR frames.");
  m->add_option("a", t->a, "Start image (EXR)")->required()->check(CLI::ExistingFile);
  m->add_option("b", t->b, "End image (EXR, the same size as A)")->required()->check(CLI::ExistingFile);
  m->add_option("--lattice", t->lattice, "Lattice JSON: degree, start and end control points (see the README)")->required()->check(CLI::ExistingFile);
  m->add_option("--frames", o.frames, "Number of frames, A and B included (default 9)")->check(CLI::Range(2, 100000));
  m->add_option("--out", t->out, "Output directory (default out/morph)");
  m->add_option("--name", o.name, "Frame file name with one run of '#' (default morph.####.exr)");
  m->add_option("--ease", o.ease, "Schedule of t over the frames, for the lattice and the colours: linear (default) or sine")
      ->check(CLI::IsMember({"linear", "sine"}));
  add_threads_option(m, o.threads);
  m->add_flag("!--no-contact-sheet", o.contact_sheet, "Do not write contact_sheet.png (up to 6 frames per row)");
  m->add_flag("--quiet,-q", o.quiet, "No progress or summary on stderr (the written paths still go to stdout)");
  return {m, [t] {
            t->o.a = t->a;
            t->o.b = t->b;
            t->o.lattice = t->lattice;
            if (!t->out.empty()) t->o.out_dir = t->out;
            return app::run_morph(t->o);
          }};
}

Command add_export(CLI::App& cli) {
  auto o = std::make_shared<app::ExportOptions>();
  auto shot = std::make_shared<std::string>();
  CLI::App* x = cli.add_subcommand("export", "Write the shot's scene at one time, baked to world space, with its camera, as glTF (.glb/.gltf).");
  x->add_option("shot", *shot, "Shot file; omitted: the built-in default shot")->check(CLI::ExistingFile);
  x->add_option("--time", o->time, "Time in seconds (default 0)");
  x->add_option("--out", o->out, "Output file, .glb or .gltf")->required();
  x->add_flag("--animation", o->animation, "Add the camera path sampled at every frame as a glTF animation");
  return {x, [o, shot] {
            if (!shot->empty()) o->shot = *shot;
            return app::run_export(*o);
          }};
}

// Runs the parsed command; its errors become one line and the documented exit code.
int run_parsed(const std::vector<Command>& commands) {
  try {
    for (const Command& c : commands) {
      if (c.app->parsed()) return c.run();
    }
    return app::kExitInput;  // unreachable: the CLI requires one subcommand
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

}  // namespace

int main(int argc, char** argv) {
  app::keep_freed_memory();
  CLI::App cli{"flythrough " FLYTHROUGH_VERSION ": ray-traced camera fly-throughs of 3D scenes, written as OpenEXR "
               "frame sequences.\nExit codes: 0 success, 1 rendering or file-system error, 2 bad command line or "
               "input file.",
               "flythrough"};
  cli.require_subcommand(1);
  cli.set_version_flag("--version", FLYTHROUGH_VERSION);
  const std::vector<Command> commands = {add_render(cli),  add_checksum(cli), add_verify(cli), add_poses(cli), add_plan(cli),
                                         add_compare(cli), add_morph(cli),    add_export(cli)};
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
  return run_parsed(commands);
}
