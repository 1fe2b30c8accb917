// ffdtb scene: generated scenes as files. `ffdtb scene export --type orchard --seed 3 --out DIR`
// writes scene.xml with its textures and the vehicle include (open it in MuJoCo's `simulate`);
// `ffdtb scene types` lists the registered types; `ffdtb scene spec --type farm` prints the default
// spec as YAML.
#include <filesystem>
#include <iostream>

#include "common/file_io.h"
#include "eval/tool/cli.h"
#include "scenes/registry.h"

namespace ffd::eval {
namespace {

struct SceneArgs {
  std::string type = "orchard";
  std::string spec_file;
  std::vector<std::string> overrides;
  std::uint64_t seed = 0;
  std::string out = "out/scene";
};

scenes::SceneSpec SpecFromArgs(const SceneArgs& args) {
  scenes::SceneSpec spec = args.spec_file.empty()
                               ? scenes::DefaultSpec(args.type)
                               : scenes::LoadSceneSpec(ResolveAssetPath(args.spec_file));
  for (const auto& o : args.overrides) scenes::ApplyOverride(&spec, o);
  return spec;
}

void Export(const SceneArgs& args) {
  namespace fs = std::filesystem;
  const scenes::SceneBundle bundle = scenes::Generate(SpecFromArgs(args), args.seed);
  fs::create_directories(args.out);
  WriteFileAtomic((fs::path(args.out) / "scene.xml").string(), bundle.mjcf);
  for (const auto& [name, bytes] : bundle.assets)
    WriteFileAtomic((fs::path(args.out) / name).string(), bytes);
  std::cout << "wrote    " << (fs::path(args.out) / "scene.xml").string() << " ("
            << bundle.info.fruit.size() << " fruit, " << bundle.info.structure.size()
            << " static shapes, " << bundle.assets.size() << " asset files)\n";
}

}  // namespace

void AddSceneCommand(CLI::App& app) {
  CLI::App* scene =
      app.add_subcommand("scene", "Generated scenes: export MJCF, list types, print default specs");
  scene->require_subcommand(1);
  auto args = std::make_shared<SceneArgs>();
  auto add_spec_options = [args](CLI::App* cmd) {
    cmd->add_option("--type", args->type, "Scene type (default spec)")->capture_default_str();
    cmd->add_option("--spec", args->spec_file, "Scene spec YAML (instead of --type)");
    cmd->add_option("--set", args->overrides, "Spec override key.sub=value (repeatable)");
  };
  CLI::App* exp = scene->add_subcommand(
      "export", "Write scene.xml, its textures and the vehicle include to a folder");
  add_spec_options(exp);
  exp->add_option("--seed", args->seed, "Scene seed")->capture_default_str();
  exp->add_option("--out", args->out, "Output folder")->capture_default_str();
  exp->callback([args] { Export(*args); });
  CLI::App* types = scene->add_subcommand("types", "List the registered scene types");
  types->callback([] {
    for (const auto& t : scenes::SceneTypes()) std::cout << t.name << "  " << t.description << "\n";
  });
  CLI::App* spec =
      scene->add_subcommand("spec", "Print a spec (default of --type, with --set applied) as YAML");
  add_spec_options(spec);
  spec->callback([args] { std::cout << scenes::SceneSpecToYaml(SpecFromArgs(*args)); });
  CLI::App* keys =
      scene->add_subcommand("keys", "Print the table of spec keys (Markdown, for docs/scenes.md)");
  keys->callback([] { std::cout << scenes::SceneSpecMarkdownTable(); });
}

}  // namespace ffd::eval
