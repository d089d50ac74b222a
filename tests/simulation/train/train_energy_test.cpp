// The work-energy balance of a train brought to a stop by its air brake: the
// kinetic energy it loses is the work of the brake shoes, the running
// resistance, the draft gears and the creep at the wheels (a conservation
// law, each term summed from the run's own forces and velocities).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "railval/simulation/train/draft_gear.hpp"
#include "train_test_support.hpp"

namespace railval::simulation::train {
namespace {

// Energy terms of a train run (J), summed step by step with the trapezoid
// rule from the powers at each accepted state.
class EnergyLedger {
 public:
  explicit EnergyLedger(const TrainModel& model) : model_(model) {}

  // The train's kinetic energy along the line: every vehicle's mass at its
  // frame's speed and every wheelset's spin (I_y (V / r0 + rate)^2 / 2).
  // The bodies' motion relative to their frame (mass-weighted zero along x)
  // and the suspensions' strain energy come and go with the vibration: they
  // are left out, and their dissipation is the balance's residual.
  double kinetic(const TrainState& s) const {
    double e = 0.0;
    for (std::size_t i = 0; i < model_.vehicles.size(); ++i) {
      const vehicle::VehicleType& v = *model_.vehicles[i].type;
      const double speed = s.vehicles[i].motion.speed;
      e += 0.5 * v.total_mass() * speed * speed;
      for (const vehicle::WheelsetSpec& w : v.wheelsets) {
        const double spin = spin_rate(v, w, s.vehicles[i]);
        e += 0.5 * v.bodies[w.body].inertia.y() * spin * spin;
      }
    }
    return e;
  }

  // Adds the step from the last observed state to `s`.
  void observe(const TrainState& s) {
    Powers p = powers(s);
    if (started_) {
      const double dt = s.time - time_;
      shoes += 0.5 * dt * (p.shoes + last_.shoes);
      resistance += 0.5 * dt * (p.resistance + last_.resistance);
      creep += 0.5 * dt * (p.creep + last_.creep);
      for (std::size_t j = 0; j < s.couplers.size(); ++j)
        into_couplers += 0.5 * (s.couplers[j].force + force_[j]) *
                         (s.couplers[j].elongation - elongation_[j]);
    } else {
      initial_kinetic = kinetic(s);
      initial_stored = stored(s);
      started_ = true;
    }
    last_ = p;
    time_ = s.time;
    force_.resize(s.couplers.size());
    elongation_.resize(s.couplers.size());
    for (std::size_t j = 0; j < s.couplers.size(); ++j) {
      force_[j] = s.couplers[j].force;
      elongation_[j] = s.couplers[j].elongation;
    }
  }

  // J the connections would give back (draft gears' and solid stops' strain).
  double stored(const TrainState& s) const {
    double e = 0.0;
    for (std::size_t j = 0; j < model_.couplings.size(); ++j)
      e += recoverable_energy(model_.couplings[j].connection, s.connections[j]);
    return e;
  }

  double initial_kinetic = 0.0, initial_stored = 0.0;
  double shoes = 0.0, resistance = 0.0, creep = 0.0, into_couplers = 0.0;  // J

 private:
  struct Powers {
    double shoes = 0.0, resistance = 0.0, creep = 0.0;  // W dissipated
  };
  static double spin_rate(const vehicle::VehicleType&, const vehicle::WheelsetSpec& w,
                          const vehicle::VehicleState& s) {
    return s.motion.speed / w.nominal_radius +
           s.v[vehicle::kBodyDofs * static_cast<Eigen::Index>(w.body) + vehicle::kPitch];
  }
  Powers powers(const TrainState& s) const {
    Powers p;
    for (std::size_t i = 0; i < model_.vehicles.size(); ++i) {
      const vehicle::VehicleType& v = *model_.vehicles[i].type;
      const vehicle::VehicleState& vs = s.vehicles[i];
      const std::vector<double>& torque = s.inputs[i].axle_torque;
      for (std::size_t w = 0; w < torque.size(); ++w)
        p.shoes -= torque[w] * spin_rate(v, v.wheelsets[w], vs);
      p.resistance -= s.inputs[i].longitudinal_force * vs.motion.speed;
      p.creep += vs.balance.creep_power;
    }
    return p;
  }

  const TrainModel& model_;
  bool started_ = false;
  double time_ = 0.0;
  Powers last_;
  std::vector<double> force_, elongation_;  // per coupling at the last state
};

// Tests the balance for an emergency stop from 80 km/h of HXD3 + 3 empty +
// 13 loaded + 3 empty C70 on level straight smooth track, the driver's valve
// moved at 1 s: kinetic energy lost = shoe work + resistance work + draft
// gears' dissipation (work into the connections less what they still hold)
// + creep work, within 0.5 % of the energy lost (the issue's). What is left
// out is the dissipation in the suspensions of the bodies' motion relative
// to their frames (the pitch and surge the coupler impacts excite) and the
// integrator's error; both are small against the brake's work, and the
// balance fails by whole percents if a force term is applied and not
// accounted for (a brake torque on the wrong wheelset, resistance at the
// wrong speed, the spin-up inertia left out: ~20 % of this train's energy).
TEST(TrainOperationLong, EnergyBalanceOfAnEmergencyStop) {
  const TrainModel model = test::library_train("HXD3 + 3*C70-empty + 13*C70-loaded + 3*C70-empty");
  TrainRunOptions o = test::operated(model, 80.0, 120.0, 1000.0,
                                     Operation{Operation::Mode::kEmergency, 0.0, 1.0, 0.0, {}});
  EnergyLedger ledger(model);
  o.on_step = [&](const TrainState& s) { ledger.observe(s); };
  TrainState state(model);
  test::NullWriter writer;
  const TrainRunSummary summary = run_train(model, {}, o, state, writer);
  ASSERT_TRUE(summary.ok() && summary.stop) << summary.brief();
  ledger.observe(state);  // the last step (the run stops before observing it)
  std::printf("[figure] %s\n", summary.brief().c_str());

  const double lost = ledger.initial_kinetic - ledger.kinetic(state);
  const double dissipated_gears = ledger.into_couplers - (ledger.stored(state) - ledger.initial_stored);
  const double accounted = ledger.shoes + ledger.resistance + ledger.creep + ledger.into_couplers;
  std::printf(
      "[figure] emergency stop from 80 km/h, 20 vehicles: kinetic energy lost %.4f MJ = shoes "
      "%.4f + resistance %.4f + draft gears %.4f (dissipated; %.4f still held) + creep %.4f MJ; "
      "residual %+.3f %%\n",
      1e-6 * lost, 1e-6 * ledger.shoes, 1e-6 * ledger.resistance, 1e-6 * dissipated_gears,
      1e-6 * (ledger.stored(state) - ledger.initial_stored), 1e-6 * ledger.creep,
      100.0 * (lost - accounted) / lost);
  // Each term is the work it must be: the brake did most, every other is
  // positive dissipation.
  EXPECT_GT(ledger.shoes, 0.8 * lost);
  EXPECT_GT(ledger.resistance, 0.0);
  EXPECT_GT(ledger.creep, 0.0);
  EXPECT_GT(dissipated_gears, 0.0);
  EXPECT_NEAR(accounted, lost, 0.005 * lost);
  // The wagons took substeps as they slowed (without them: -0.71 %).
  EXPECT_GT(summary.most_substeps, 1);
}

}  // namespace
}  // namespace railval::simulation::train
