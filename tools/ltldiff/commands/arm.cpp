// ltldiff arm: forward and inverse kinematics of the Panda, one pose or joint vector a line.
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "../command.hpp"
#include "ltldiff/arm/ik.hpp"
#include "ltldiff/arm/kinematics.hpp"
#include "ltldiff/arm/panda.hpp"

namespace ltldiff::cli {
namespace arm_command_impl {
namespace {

namespace arm = ltldiff::arm;

// One input line of seven numbers and where it came from.
struct row {
  std::size_t line;
  std::array<double, 7> values;
};

// Every line of `text` with seven finite numbers separated by commas and/or blanks; blank
// lines and lines starting with '#' are skipped. A bad line is an error naming it
// ("<stdin>:3: expected 7 numbers, got 6"); nothing is computed before all lines are read.
std::vector<row> read_rows(const std::string& text, const std::string& source, const char* what) {
  std::vector<row> rows;
  std::size_t line = 0, begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::string l = text.substr(begin, end - begin);
    begin = end + 1;
    ++line;
    if (!l.empty() && l.back() == '\r') l.pop_back();
    const std::size_t first = l.find_first_not_of(" \t");
    if (first == std::string::npos || l[first] == '#') continue;
    const std::string where = source + ':' + std::to_string(line) + ": ";
    // With a comma on the line, commas split fields (blanks around them are padding, an
    // empty field is an error); without one, runs of blanks split them.
    std::vector<std::string> fields;
    const bool csv = l.find(',') != std::string::npos;
    for (std::size_t at = first; at <= l.size();) {
      std::size_t stop = csv ? l.find(',', at) : l.find_first_of(" \t", at);
      if (stop == std::string::npos) stop = l.size();
      const std::string part = l.substr(at, stop - at);
      const std::size_t pb = part.find_first_not_of(" \t");
      if (pb != std::string::npos)
        fields.push_back(part.substr(pb, part.find_last_not_of(" \t") - pb + 1));
      else if (csv)
        throw error::create(where + "empty field " + std::to_string(fields.size() + 1));
      at = stop + 1;
    }
    if (fields.size() != 7)
      throw error::create(where + "expected 7 " + what + ", got " + std::to_string(fields.size()));
    row r{line, {}};
    for (std::size_t i = 0; i < 7; ++i) {
      const auto v = tools::parse_number<double>(fields[i]);
      if (!v || !std::isfinite(*v))
        throw error::create(where + "field " + std::to_string(i + 1) +
                            " is not a finite number: '" + fields[i] + "'");
      r.values[i] = *v;
    }
    rows.push_back(r);
  }
  return rows;
}

void append_pose(std::string& out, const arm::frame<double>& f) {
  const Eigen::Vector4d q = arm::to_wxyz<double>(f.rotation);
  for (int i = 0; i < 3; ++i) out += format_number(f.translation[i]) + ' ';
  for (int i = 0; i < 4; ++i) out += format_number(q[i]) + (i == 3 ? "" : " ");
}

int run_fk(const std::string& path, bool jacobian) {
  const std::vector<row> rows =
      read_rows(read_input(path, "joint file"), input_name(path), "joint values");
  const arm::panda_chain<double> chain = arm::panda();
  arm::chain_frames<double, 7> f;
  Eigen::Matrix<double, 6, 7> j;
  std::string out;
  for (const row& r : rows) {
    const Eigen::Map<const Eigen::Matrix<double, 7, 1>> q(r.values.data());
    arm::forward_kinematics(chain, q, f, j, arm::jacobian_point::flange);
    append_pose(out, f.tcp);
    out += ' ';
    append_pose(out, f.flange);
    if (jacobian)
      for (int k = 0; k < 6; ++k)
        for (int c = 0; c < 7; ++c) out += ' ' + format_number(j(k, c));
    out += '\n';
  }
  std::cout << out;
  return 0;
}

int run_ik(const std::string& path, std::uint64_t seed) {
  const std::string source = input_name(path);
  const std::vector<row> rows = read_rows(read_input(path, "pose file"), source, "pose values");
  // Every target first, so a bad quaternion is reported before any answer is printed.
  std::vector<arm::frame<double>> targets;
  for (const row& r : rows) {
    const auto& v = r.values;
    arm::frame<double> target;
    target.translation = Eigen::Vector3d(v[0], v[1], v[2]);
    try {
      target.rotation = arm::from_wxyz(v[3], v[4], v[5], v[6]);
    } catch (const ltldiff::error& e) {  // "ltldiff::arm::from_wxyz: <reason>"
      const std::string_view what = e.what();
      const std::size_t colon = what.find(": ");
      throw error::create(
          source + ':' + std::to_string(r.line) + ": " +
          std::string(colon == std::string_view::npos ? what : what.substr(colon + 2)));
    }
    targets.push_back(target);
  }
  const arm::ik_solver<double, 7> solver(arm::panda());
  std::mt19937_64 engine(seed);
  int failed = 0;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const row& r = rows[t];
    const arm::ik_result<double, 7> s = solver.solve(targets[t], arm::panda_rest_pose(), engine);
    std::string out;
    if (s.converged) {
      for (int i = 0; i < 7; ++i) out += format_number(s.q[i]) + (i == 6 ? "\n" : " ");
    } else {
      out = "nan nan nan nan nan nan nan\n";
      std::cerr << "ltldiff arm ik: " << source << ':' << r.line
                << ": no solution within the joint limits (closest: position error "
                << format_number(s.position_error) << " m, orientation error "
                << format_number(s.orientation_error) << " rad after " << s.attempts
                << " attempts)\n";
      ++failed;
    }
    std::cout << out << std::flush;
  }
  return failed ? 1 : 0;
}

int run(args& a) {
  // Flags first (args reads them anywhere), then the sub-command and the input.
  const bool jacobian = a.flag("--jacobian");
  const auto seed_text = a.option("--seed");
  const std::vector<std::string> p = a.positionals(1, 2);
  const std::string path = p.size() == 2 ? p[1] : "-";
  if (p[0] == "fk") {
    if (seed_text) throw usage_error::create("--seed is an option of 'arm ik'");
    return run_fk(path, jacobian);
  }
  if (p[0] == "ik") {
    if (jacobian) throw usage_error::create("--jacobian is an option of 'arm fk'");
    const std::uint64_t seed =
        seed_text ? parse_number<std::uint64_t>(*seed_text, "--seed") : std::uint64_t{0};
    return run_ik(path, seed);
  }
  throw usage_error::create("unknown sub-command '" + p[0] + "' (fk or ik)");
}

}  // namespace
}  // namespace arm_command_impl

extern const command arm_command{
    "arm", helper_summary("arm"),
    "usage: ltldiff arm fk [FILE | -] [--jacobian]\n"
    "       ltldiff arm ik [FILE | -] [--seed S]\n"
    "\n"
    "The arm is ManiSkill's Panda (docs/arm.md); poses are in the robot base frame, in m, as\n"
    "x y z qw qx qy qz (a wxyz quaternion, printed with qw >= 0; ik normalises the quaternion\n"
    "it is given). Input: 7 numbers a line,\n"
    "separated by commas or blanks, from FILE or standard input ('-' or none); blank lines\n"
    "and lines starting with '#' are skipped. A line that is not 7 finite numbers (or, for\n"
    "ik, whose quaternion has zero norm) is an error naming it, before anything is printed.\n"
    "\n"
    "fk   joint positions (rad) -> one line each: the TCP pose, then the flange pose.\n"
    "  --jacobian   then the 42 entries of the 6x7 geometric Jacobian at the flange, row by\n"
    "               row, linear-velocity rows first\n"
    "ik   target TCP poses -> one line each: 7 joint positions within the limits, reaching the\n"
    "     pose to 1e-5 m and 1e-4 rad; damped least squares from the rest pose, then up to 20\n"
    "     random restarts. An unreachable target prints 7 'nan' and a message naming its line\n"
    "     on standard error.\n"
    "  --seed S     seed of the restarts' random engine (default 0); same seed, same answers\n"
    "Exit status: 0 done, 1 some ik target not reached, 2 error.\n",
    arm_command_impl::run};

}  // namespace ltldiff::cli
