#include "thermodem/scenario/notch_reader.hpp"

#include <stdexcept>

namespace dem::scenario_detail {

NotchSpec read_notch(const Context& ctx, const Field& f, std::optional<double> box_side_m) {
  const Map m(ctx, f, "sample.notch", /*null_is_empty=*/false);
  NotchSpec n;
  const Field position = m.required("position_m"), depth = m.required("depth_m");
  const auto normal = m.optional("normal"), face = m.optional("face");
  if (normal) n.normal_axis = static_cast<int>(m.choice(*normal));
  if (face) n.face = static_cast<Face>(m.choice(*face));
  n.position_m = m.number(position);
  n.depth_m = m.number(depth);
  if (!box_side_m) return n;  // a loaded sample's box is checked when it is cut
  try {
    check_notch(n, Vec3::Zero(), Vec3::Constant(*box_side_m));
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    const std::string key = what.substr(0, what.find(':'));
    const std::optional<Field> at = key == "face" ? face : key == "normal" ? normal
                                  : key == "position_m" ? std::optional<Field>(position) : std::optional<Field>(depth);
    fail(ctx, at ? at->node : f.node, m.child_path(key) + what.substr(key.size()));
  }
  return n;
}

}  // namespace dem::scenario_detail
