// The slope form as a ModelState: the state vector is SlopeSystem's layout
// (l_0, r_0, ..., l_{N-1}, r_{N-1}, X0, Z0); peaks for trajectories are rebuilt from the slopes and
// the tracked first valley (X0, Z0).
#include "model_state.hpp"
#include "slope_rhs.hpp"

namespace nvs::coarsen1d {

namespace {

class SlopeModelState final : public ModelState {
 public:
  SlopeModelState(const Landscape& initial, const ModelParams& params, double atol)
      : landscape_(initial), params_(params), atol_(atol) {
    for (std::size_t i = 0; i < initial.size(); ++i) records_.ids.push_back(static_cast<int>(i));
    rebuild();
  }

  OdeSystem& system() override { return *system_; }

  void state_vector(std::vector<double>& y) const override {
    y.resize(2 * landscape_.size() + 2);
    for (std::size_t i = 0; i < landscape_.size(); ++i) {
      y[2 * i] = landscape_.l[i];
      y[2 * i + 1] = landscape_.r[i];
    }
    y[2 * landscape_.size()] = records_.first_valley_x;
    y[2 * landscape_.size() + 1] = records_.first_valley_z;
  }

  void load(const std::vector<double>& y) override {
    for (std::size_t i = 0; i < landscape_.size(); ++i) {
      landscape_.l[i] = y[2 * i];
      landscape_.r[i] = y[2 * i + 1];
    }
    if (landscape_.left_wall_heap) landscape_.l[0] = 0.0;
    if (landscape_.right_wall_heap) landscape_.r.back() = 0.0;
    records_.first_valley_x = y[2 * landscape_.size()];
    records_.first_valley_z = y[2 * landscape_.size() + 1];
  }

  const Landscape& landscape() const override { return landscape_; }

  EventKind apply_event(std::size_t heap, Side side) override {
    const EventKind kind = apply_slope_event(landscape_, records_, heap, side, params_.boundary, params_.tan_alpha);
    rebuild();
    return kind;
  }

  const std::vector<int>& ids() const override { return records_.ids; }

  Snapshot snapshot(double t) const override {
    const Profile profile = reconstruct_profile(landscape_, params_.tan_alpha);
    Snapshot s;
    s.t = t;
    s.ids = records_.ids;
    s.l = landscape_.l;
    s.r = landscape_.r;
    for (std::size_t i = 0; i < landscape_.size(); ++i) {
      s.x.push_back(records_.first_valley_x + profile.peak_x[i]);
      s.z.push_back(records_.first_valley_z + profile.peak_z[i]);
    }
    return s;
  }

 private:
  void rebuild() { system_ = std::make_unique<SlopeSystem>(landscape_, params_, atol_); }

  Landscape landscape_;
  ModelParams params_;
  double atol_;
  HeapRecords records_;
  std::unique_ptr<SlopeSystem> system_;
};

}  // namespace

std::unique_ptr<ModelState> make_slope_model_state(const Landscape& initial, const ModelParams& params, double atol) {
  return std::make_unique<SlopeModelState>(initial, params, atol);
}

}  // namespace nvs::coarsen1d
