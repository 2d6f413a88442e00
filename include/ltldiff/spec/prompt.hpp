// ltldiff/spec/prompt.hpp — the prompts of the specification generator: the paper's system
// prompt and task-description template (appendix "Prompt Template For LTLf", verbatim), and
// ltldiff's re-examination prompt.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace ltldiff::spec {

// The paper's system prompt, verbatim (also data/prompts/paper_system_prompt.txt; a test keeps
// the two equal).
inline constexpr std::string_view paper_system_prompt =
    R"(You are an expert in robotics and formal methods.

Given a task description, produce ONLY valid JSON with the fields:
{
  "task": "<short name of the task>",
  "propositions": [
    "<atomic proposition 1>",
    "<atomic proposition 2>",
    "..."
  ],
  "ltl_formula": "<detailed and structured LTL formula that uses all propositions and temporal operators (U, F, G) to encode the task>"
}

The LTL must:
- Use at least one temporal operator for ordering, such as U or G.
- Show conditions before and after the main event.
- Explicitly mention all propositions in the formula.
- Use ! for negation.
- Do not include any text outside the JSON.
- No explanations, no commentary.

Return only the JSON object.
)";

// The paper's task-description layout: "Task: <name>", "Agent: <n>", the description, a blank
// line, "Target Condition:" and the condition.
[[nodiscard]] inline std::string task_description(std::string_view task, int agents,
                                                  std::string_view description,
                                                  std::string_view target_condition) {
  std::string s = "Task: ";
  s.append(task).append("\nAgent: ").append(std::to_string(agents)).append("\n");
  s.append(description).append("\n\nTarget Condition:\n").append(target_condition).append("\n");
  return s;
}

// ltldiff's re-examination step (the paper: "Qwen then re-examines the task description and
// target condition to select the most appropriate formula"): the task text and the numbered
// candidates; the model answers with a number.
inline constexpr std::string_view reexamine_system_prompt =
    "You are an expert in robotics and formal methods. You review LTLf task specifications.\n";

[[nodiscard]] inline std::string reexamine_prompt(std::string_view description,
                                                  const std::vector<std::string>& candidates_json) {
  std::string s = "Task description:\n";
  s.append(description);
  s += "\n\nCandidate specifications:\n";
  for (std::size_t i = 0; i < candidates_json.size(); ++i)
    s.append("[")
        .append(std::to_string(i + 1))
        .append("] ")
        .append(candidates_json[i])
        .append("\n");
  s += "\nRe-examine the task description and the target condition, and choose the candidate "
       "whose LTL formula encodes the task most faithfully: the order of events, the "
       "coordination between agents, and the target condition. Answer with the number of the "
       "candidate only.\n";
  return s;
}

}  // namespace ltldiff::spec
