// ltldiff generate: an LTLf specification from a task description, by a language model.
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>

#include "../command.hpp"
#include "ltldiff/spec/generate.hpp"
#include "ltldiff/spec/replay_model.hpp"
#if LTLDIFF_HAVE_HTTP
#include "ltldiff/spec/chat_model.hpp"
#endif

namespace ltldiff::cli {
namespace generate_command_impl {
namespace {

using model_fn = std::function<std::string(std::string_view, std::string_view)>;

model_fn make_model(const std::optional<std::string>& replay, const std::optional<std::string>& url,
                    const std::optional<std::string>& model_name) {
  if (replay) {
    if (url || model_name)
      throw usage_error::create("--replay and --endpoint/--model exclude each other");
    auto m = std::make_shared<spec::replay_model>(*replay);
    return [m](std::string_view s, std::string_view u) { return (*m)(s, u); };
  }
#if LTLDIFF_HAVE_HTTP
  spec::chat_endpoint e = spec::chat_endpoint_from_environment();
  if (url) e.base_url = *url;
  if (model_name) e.model = *model_name;
  if (e.base_url.empty())
    throw usage_error::create("give --replay FILE, or --endpoint URL (or LTLDIFF_LLM_BASE_URL)");
  auto m = std::make_shared<spec::chat_model>(e);
  return [m](std::string_view s, std::string_view u) { return (*m)(s, u); };
#else
  throw error::create(
      "this ltldiff was built without HTTP support (install libcpp-httplib-dev and "
      "reconfigure); use --replay FILE");
#endif
}

std::string first_line(const std::string& s) {
  return s.substr(0, s.find('\n'));
}

int run(args& a) {
  const auto task_file = a.option("--task-file");
  const auto replay = a.option("--replay");
  const auto url = a.option("--endpoint");
  const auto model_name = a.option("--model");
  const auto record = a.option("--record");
  const auto out = a.option("--out");
  const auto k_text = a.option("-k");
  (void)a.positionals(0, 0);
  if (!task_file) throw usage_error::create("missing --task-file FILE");
  spec::generate_options o;
  if (k_text) o.k = parse_number<std::size_t>(*k_text, "-k", 1, 100);
  const std::string description = read_input(*task_file, "task file");
  model_fn model = make_model(replay, url, model_name);
  if (record) {
    auto rec = std::make_shared<spec::recording_model<model_fn>>(model, *record);
    model = [rec](std::string_view s, std::string_view u) { return (*rec)(s, u); };
  }
  o.on_candidate = [&](const spec::candidate& c) {
    const bool kept = c.status == spec::candidate_status::kept;
    std::cerr << "candidate " << c.index << '/' << o.k << ": "
              << padded(spec::to_string(c.status), 10) << (kept ? c.written : first_line(c.reason))
              << '\n';
  };
  spec::generation_result r = spec::generate_spec(description, model, o);
  if (!r.spec) {
    std::cerr << "no valid specification among " << o.k << " candidates\n";
    return 2;
  }
  std::cerr << "chose candidate " << r.report.chosen << ": " << r.report.selection << '\n';
  for (const std::string& w : r.spec->warnings()) std::cerr << "warning: " << w << '\n';
  const std::string json = r.spec->to_json() + "\n";
  if (out) {
    std::ofstream f(*out, std::ios::binary);
    if (!(f << json)) throw error::create("cannot write '" + *out + "'");
    std::cerr << "wrote " << *out << '\n';
  } else {
    std::cout << json;
  }
  return 0;
}

}  // namespace
}  // namespace generate_command_impl

extern const command generate_command{
    "generate", helper_summary("generate"),
    "usage: ltldiff generate --task-file T.txt (--endpoint URL --model NAME | --replay FILE)\n"
    "                        [-k 10] [--out spec.json] [--record FILE]\n"
    "\n"
    "Asks the model k times with the paper's prompt, validates each answer, lets the model\n"
    "re-examine the distinct valid ones (or falls back to the largest group of equivalent\n"
    "candidates) and prints the chosen {task, propositions, ltl_formula} JSON. One line per\n"
    "candidate goes to standard error.\n"
    "  --task-file T   the task description (Task:, Agent:, description, Target Condition:)\n"
    "  --endpoint URL  an OpenAI-compatible server (default LTLDIFF_LLM_BASE_URL); the API key\n"
    "                  comes from LTLDIFF_LLM_API_KEY\n"
    "  --model NAME    the model to ask (default LTLDIFF_LLM_MODEL)\n"
    "  --replay FILE   answer from recorded answers (JSON Lines) instead of a server\n"
    "  --record FILE   append every question and answer to FILE, for --replay later\n"
    "  -k N            candidates to ask for (default 10)\n"
    "  --out FILE      write the specification to FILE instead of standard output\n"
    "Exit status: 0 a specification was chosen, 2 none was valid or an error.\n",
    generate_command_impl::run};

}  // namespace ltldiff::cli
