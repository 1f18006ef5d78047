#include "slot_inverse.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "openral_hal/config_error.hpp"

namespace openral::bindings
{
namespace
{

// The dispatcher's bound on the float64 neighbours tried around (value - offset) / scale.
constexpr int kSearchSteps = 4096;

// Compiled with -ffp-contract=off (bindings/CMakeLists.txt): a fused multiply-add would round
// differently from the packer and from Python's float arithmetic.
double pack_slot(double scale, double offset, double x) noexcept { return scale * x + offset; }

bool same(double y, double value) noexcept
{
  return y == value && std::signbit(y) == std::signbit(value);
}

}  // namespace

std::pair<double, bool> invert_slot(double scale, double offset, double value) noexcept
{
  double x = (value - offset) / scale;
  double y = pack_slot(scale, offset, x);
  if (same(y, value)) return {x, true};
  double best = x;
  double best_err = std::fabs(y - value);
  // pack_slot is monotonic in x: walk towards `value` until the packing passes it.
  const bool below = y < value;
  const double toward = below == (scale > 0) ? std::numeric_limits<double>::infinity()
                                             : -std::numeric_limits<double>::infinity();
  for (int i = 0; i < kSearchSteps; ++i) {
    x = std::nextafter(x, toward);
    y = pack_slot(scale, offset, x);
    const double err = std::fabs(y - value);
    if (same(y, value)) return {x, true};
    if (err < best_err) {
      best = x;
      best_err = err;
    }
    if ((y < value) != below && y != value) break;
  }
  return {best, false};
}

SlotInverse::SlotInverse(const hal::ActionLayout & layout, bool check_constants)
    : name_(layout.name), size_(layout.size), check_constants_(check_constants)
{
  for (const hal::LayoutSlice & s : layout.slices) {
    for (std::size_t k = 0; k < s.width(); ++k) {
      Slot slot;
      slot.source = s.source;
      slot.field = s.source == hal::SliceSource::kConstant ? 0 : s.fields.at(k);
      slot.scale = s.scale.at(k);
      slot.offset = s.offset.at(k);
      slot.fallback = s.defaults.at(k);
      slot.slice = s.name;
      slot.index = s.start + k;
      if (s.source != hal::SliceSource::kConstant && slot.scale == 0.0) {
        throw hal::ConfigError("layout " + layout.name + ": slice " + s.name +
                               " scale must be nonzero to be inverted");
      }
      slots_.push_back(slot);
    }
    if (s.source == hal::SliceSource::kCartesianDelta) has_[0] = true;
    if (s.source == hal::SliceSource::kBodyTwist) has_[1] = true;
    if (s.source == hal::SliceSource::kGripper) has_[2] = true;
  }
}

std::optional<InvertedRow> SlotInverse::invert(const double * row, std::string & error) const
{
  for (std::size_t i = 0; i < size_; ++i) {
    if (!std::isfinite(row[i])) {
      error = "layout " + name_ + ": slot " + std::to_string(i) + " is not finite";
      return std::nullopt;
    }
  }
  InvertedRow out;
  // (source, component) -> the slot that set it (the dispatcher's `owner`), -1 = none yet.
  std::array<std::array<int, 6>, 3> owner{};
  for (auto & o : owner) o.fill(-1);
  for (const Slot & s : slots_) {
    const double value = row[s.index];
    if (s.source == hal::SliceSource::kConstant) {
      if (check_constants_ && value != s.fallback) {
        error = "layout " + name_ + ": slot " + std::to_string(s.index) + " (" + s.slice +
                ") is constant " + std::to_string(s.fallback);
        return std::nullopt;
      }
      if (!same(value, s.fallback)) out.exact = false;
      continue;
    }
    const int src = s.source == hal::SliceSource::kCartesianDelta ? 0
                    : s.source == hal::SliceSource::kBodyTwist    ? 1
                                                                  : 2;
    double * component = src == 0   ? &out.cartesian[s.field]
                         : src == 1 ? &out.body_twist[s.field]
                                    : &out.gripper;
    int & first = owner[static_cast<std::size_t>(src)][s.field];
    if (first >= 0) {  // a second slot of the same component: it must agree
      if (same(pack_slot(s.scale, s.offset, *component), value)) continue;
      error = "layout " + name_ + ": slots " + std::to_string(first) + " and " +
              std::to_string(s.index) + " set one component to different values";
      return std::nullopt;
    }
    const auto [x, exact] = invert_slot(s.scale, s.offset, value);
    first = static_cast<int>(s.index);
    *component = x;
    out.exact = out.exact && exact;
  }
  return out;
}

}  // namespace openral::bindings
