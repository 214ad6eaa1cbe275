#include "detector/tracking/person_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "core/error.h"
#include "core/rng.h"
#include "detector/tracking/constant_velocity.h"
#include "tests/test_util.h"

namespace tofir::detector {
namespace {

constexpr double kDt_s = 0.1;  // 10 Hz updates

GroundDetection At(const Eigen::Vector2d& p_m, const Eigen::Matrix2d& R_m2) {
  GroundDetection d;
  d.position_m = p_m;
  d.covariance_m2 = R_m2;
  d.score = 1;
  return d;
}
GroundDetection At(double x_m, double y_m, double sigma_m) {
  return At(Eigen::Vector2d(x_m, y_m), sigma_m * sigma_m * Eigen::Matrix2d::Identity());
}

// The numbers a Python script prints (whitespace separated).
std::vector<double> PythonNumbers(const std::string& script) {
  std::string output;
  EXPECT_EQ(testing::RunCommand(std::string(TOFIR_PYTHON) + " -c \"" + script + "\"", &output), 0)
      << output;
  std::istringstream in(output);
  std::vector<double> values;
  for (double v; in >> v;) values.push_back(v);
  return values;
}

std::string Python(const Eigen::Matrix2d& R) {
  std::ostringstream s;
  s.precision(17);
  s << "n.array([[" << R(0, 0) << "," << R(0, 1) << "],[" << R(1, 0) << "," << R(1, 1) << "]])";
  return s.str();
}

TEST(TrackerConfig, DefaultsValidateAndEachRangeIsChecked) {
  EXPECT_NO_THROW(TrackerConfig{}.Validate());
  const std::vector<std::function<void(TrackerConfig*)>> bad = {
      [](TrackerConfig* c) { c->accel_psd_m2ps3 = 0; },
      [](TrackerConfig* c) { c->accel_psd_m2ps3 = 101; },
      [](TrackerConfig* c) { c->gate_probability = 0; },
      [](TrackerConfig* c) { c->gate_probability = 1; },
      [](TrackerConfig* c) { c->max_walking_speed_mps = 0; },
      [](TrackerConfig* c) { c->max_walking_speed_mps = 16; },
      [](TrackerConfig* c) { c->confirm_window = 0; },
      [](TrackerConfig* c) { c->confirm_window = 33; },
      [](TrackerConfig* c) { c->confirm_hits = 0; },
      [](TrackerConfig* c) { c->confirm_hits = 6; },
      [](TrackerConfig* c) { c->tentative_max_misses = 0; },
      [](TrackerConfig* c) { c->tentative_max_misses = 4; },  // > N - M + 1 = 3
      [](TrackerConfig* c) { c->confirmed_max_misses = 0; },
      [](TrackerConfig* c) { c->confirmed_max_misses = 1001; },
  };
  for (size_t k = 0; k < bad.size(); ++k) {
    TrackerConfig config;
    bad[k](&config);
    EXPECT_THROW(config.Validate(), core::Error) << "case " << k;
    EXPECT_THROW(PersonTracker{config}, core::Error) << "case " << k;
  }
}

TEST(PersonTracker, GateIsTheChiSquareQuantile) {
  // -2 ln(1 - 0.99) = 2 ln 100 = 9.210340371976183; the 2-dof chi-square CDF is 1 - e^(-x/2).
  EXPECT_NEAR(ChiSquare2Quantile(0.99), 9.210340371976183, 1e-12);
  EXPECT_NEAR(1 - std::exp(-ChiSquare2Quantile(0.9) / 2), 0.9, 1e-15);
}

TEST(PersonTracker, SecondUpdateEstimateIsTheClosedForm) {
  // Birth at z1 with P = diag(r I, s I), s = v_max² / gate; after dt the predicted position
  // variance is p = r + s dt² + q dt³/3 and its covariance with velocity c = s dt + q dt²/2. The
  // second detection z2 = z1 + v dt (residual v dt, S = p + r) gives
  //   position  z1 + p / (p + r) v dt,   velocity  c / (p + r) v dt.
  const TrackerConfig config;
  const double r = 0.05 * 0.05, q = config.accel_psd_m2ps3;
  const double s = std::pow(config.max_walking_speed_mps, 2) / ChiSquare2Quantile(0.99);
  const double p = r + s * kDt_s * kDt_s + q * std::pow(kDt_s, 3) / 3;
  const double c = s * kDt_s + q * kDt_s * kDt_s / 2;
  const Eigen::Vector2d z1(4, -1), v(1.2, -0.5);
  PersonTracker tracker(config);
  tracker.Update(0, {At(z1.x(), z1.y(), 0.05)});
  tracker.Update(kDt_s, {At(z1.x() + v.x() * kDt_s, z1.y() + v.y() * kDt_s, 0.05)});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  const Track& t = tracker.tracks()[0];
  EXPECT_TRUE(t.state.head<2>().isApprox(z1 + p / (p + r) * v * kDt_s, 1e-14));
  EXPECT_TRUE(t.state.tail<2>().isApprox(c / (p + r) * v * kDt_s, 1e-14));
}

TEST(PersonTracker, ExactAfterTwoUpdatesWithTinyNoise) {
  // With r and q -> 0 the closed form above gives position z2 and velocity (z2 - z1) / dt:
  // the relative errors are O(r / (s dt²)) ~ 1e-10 and O(q dt / s) ~ 1e-10.
  TrackerConfig config;
  config.accel_psd_m2ps3 = 1e-9;
  PersonTracker tracker(config);
  const double sigma_m = 1e-6;
  tracker.Update(0, {At(4, -1, sigma_m)});
  tracker.Update(kDt_s, {At(4.12, -1.05, sigma_m)});
  const Track& t = tracker.tracks()[0];
  EXPECT_LT((t.state - Eigen::Vector4d(4.12, -1.05, 1.2, -0.5)).norm(), 1e-8) << t.state;
}

TEST(PersonTracker, NoiseFreeConstantVelocityConverges) {
  // Detections exactly on the walk (R still 0.05² m²): the error shrinks by the spectral radius
  // of (I - K H) F at steady state, 0.62 per update at these settings (scipy), so 80 updates
  // take the initial velocity error of 1.3 m/s below 1e-12.
  PersonTracker tracker;
  const Eigen::Vector2d p0(1, 2), v(1.2, 0.5);
  for (int k = 0; k <= 80; ++k) {
    const Eigen::Vector2d p = p0 + v * k * kDt_s;
    tracker.Update(k * kDt_s, {At(p.x(), p.y(), 0.05)});
  }
  ASSERT_EQ(tracker.tracks().size(), 1u);
  const Track& t = tracker.tracks()[0];
  EXPECT_LT((t.state.head<2>() - (p0 + v * 8.0)).norm(), 1e-9);
  EXPECT_LT((t.state.tail<2>() - v).norm(), 1e-9);
  EXPECT_TRUE(t.confirmed);
  EXPECT_EQ(t.hits, 81);
}

TEST(PersonTracker, SteadyStateCovarianceIsTheRiccatiSolution) {
  // The covariance does not depend on the data: after 100 updates it is the fixed point of the
  // Riccati recursion. scipy's solve_discrete_are(F', H', Q, R) gives the predicted one P-, the
  // updated one is P- - P- H' S^-1 H P-. Convergence is geometric (relative 5e-15 after 50
  // updates at these settings), so the tolerance is rounding.
  Eigen::Matrix2d R;
  R << 0.0025, 0.001, 0.001, 0.004;  // correlated axes
  PersonTracker tracker;
  for (int k = 0; k <= 100; ++k) tracker.Update(k * kDt_s, {At(Eigen::Vector2d(0.1 * k, 0), R)});
  const std::vector<double> dare = PythonNumbers(
      "import numpy as n;from scipy.linalg import solve_discrete_are as d;"
      "t=0.1;q=1.0;I=n.eye(2);F=n.block([[I,t*I],[0*I,I]]);"
      "Q=q*n.block([[t**3/3*I,t**2/2*I],[t**2/2*I,t*I]]);H=n.hstack([I,0*I]);R=" +
      Python(R) +
      ";P=d(F.T,H.T,Q,R);S=H@P@H.T+R;P=P-P@H.T@n.linalg.solve(S,H@P);"
      "print(' '.join(map(repr,P.ravel())))");
  ASSERT_EQ(dare.size(), 16u);
  const Eigen::Matrix4d expected = Eigen::Map<const Eigen::Matrix4d>(dare.data()).transpose();
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_TRUE(tracker.tracks()[0].covariance.isApprox(expected, 1e-10))
      << tracker.tracks()[0].covariance - expected;
}

// One seeded run: a walker drawn from the filter's own model (start velocity from the birth
// prior, white acceleration of PSD q, detections with noise R). Returns the normalised
// estimation error squared of the last update, e' P^-1 e.
double RunNees(uint64_t run, const TrackerConfig& config, const Eigen::Matrix2d& R, int updates) {
  core::Rng rng(17, core::Stream::kDataset, run);
  const Eigen::Matrix2d L_R = R.llt().matrixL();
  const Eigen::Matrix4d L_Q = CvProcessNoise(kDt_s, config.accel_psd_m2ps3).llt().matrixL();
  const double birth_sigma_mps =
      config.max_walking_speed_mps / std::sqrt(ChiSquare2Quantile(config.gate_probability));
  Eigen::Vector4d truth(rng.Normal(), rng.Normal(), birth_sigma_mps * rng.Normal(),
                        birth_sigma_mps * rng.Normal());
  PersonTracker tracker(config);
  for (int k = 0; k < updates; ++k) {
    if (k > 0) {
      const Eigen::Vector4d w(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal());
      truth = CvTransition(kDt_s) * truth + L_Q * w;
    }
    const Eigen::Vector2d noise(rng.Normal(), rng.Normal());
    tracker.Update(k * kDt_s, {At(truth.head<2>() + L_R * noise, R)});
  }
  EXPECT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].hits, updates);
  const Track& t = tracker.tracks()[0];
  const Eigen::Vector4d e = t.state - truth;
  return e.dot(t.covariance.llt().solve(e));
}

TEST(PersonTracker, EstimationErrorIsConsistentWithTheCovariance) {
  // Chi-square NEES test (Bar-Shalom sec. 5.4.2): with truth drawn from the filter's model the
  // error is N(0, P), so the sum of e' P^-1 e over M runs is chi-square with 4 M dof; it must lie
  // in that distribution's central 99 % interval (scipy). The gate is widened to 1 - 1e-9 so that
  // no detection of the 60 x 400 is gated out (which would make a run coast).
  TrackerConfig config;
  config.gate_probability = 1 - 1e-9;
  Eigen::Matrix2d R;
  R << 0.01, 0.004, 0.004, 0.02;
  constexpr int kRuns = 400;
  double sum = 0;
  for (int run = 0; run < kRuns; ++run) sum += RunNees(run, config, R, 60);
  const std::vector<double> bounds = PythonNumbers(
      "from scipy.stats import chi2;print(chi2.ppf(0.005,1600),chi2.ppf(0.995,1600))");
  ASSERT_EQ(bounds.size(), 2u);
  EXPECT_GT(sum, bounds[0]);
  EXPECT_LT(sum, bounds[1]);
}

// The id of the confirmed track nearest p within 0.5 m (5 sigma of the detections), or -1.
int NearestConfirmedId(const std::vector<Track>& tracks, const Eigen::Vector2d& p) {
  int id = -1;
  double best_m = 0.5;
  for (const Track& t : tracks) {
    const double d_m = (t.state.head<2>() - p).norm();
    if (t.confirmed && d_m < best_m) {
      best_m = d_m;
      id = t.id;
    }
  }
  return id;
}

// Two walkers a0 + va t and b0 + vb t with noisy detections (sigma 0.1 m) for 10 s; true when
// the tracks following them at before_s (ahead of their crossing) follow the same walkers at
// the end, each with its own id.
bool CrossingKeepsIds(uint64_t seed, double before_s, const Eigen::Vector2d& a0,
                      const Eigen::Vector2d& va, const Eigen::Vector2d& b0,
                      const Eigen::Vector2d& vb) {
  core::Rng rng(seed, core::Stream::kDataset);
  const double sigma_m = 0.1;
  const auto detect = [&](const Eigen::Vector2d& p) {
    return At(p.x() + sigma_m * rng.Normal(), p.y() + sigma_m * rng.Normal(), sigma_m);
  };
  PersonTracker tracker;
  int id_a = -1, id_b = -1;
  const int updates = 100, before = static_cast<int>(std::lround(before_s / kDt_s));
  for (int k = 0; k < updates; ++k) {
    const double t = k * kDt_s;
    const GroundDetection a = detect(a0 + va * t), b = detect(b0 + vb * t);
    // The detector's order carries no identity: it alternates.
    tracker.Update(
        t, k % 2 == 0 ? std::vector<GroundDetection>{a, b} : std::vector<GroundDetection>{b, a});
    if (k == before) {
      id_a = NearestConfirmedId(tracker.tracks(), a0 + va * t);
      id_b = NearestConfirmedId(tracker.tracks(), b0 + vb * t);
    }
  }
  const double end_s = (updates - 1) * kDt_s;
  return id_a >= 0 && id_b >= 0 && id_a != id_b &&
         NearestConfirmedId(tracker.tracks(), a0 + va * end_s) == id_a &&
         NearestConfirmedId(tracker.tracks(), b0 + vb * end_s) == id_b;
}

TEST(PersonTracker, TwoPeopleCrossingKeepTheirIds) {
  // 100 seeded runs of each crossing, detections with sigma 0.1 m at 10 Hz, default config.
  int head_on = 0, right_angle = 0, coincident = 0;
  for (uint64_t seed = 0; seed < 100; ++seed) {
    // Head on, passing 0.6 m apart (6 sigma) at t = 5 s.
    head_on += !CrossingKeepsIds(seed, 3.0, {0, 0.3}, {1.4, 0}, {14, -0.3}, {-1.4, 0});
    // At right angles, the second 0.4 s behind the first at the crossing point (0.42 m apart
    // at the closest).
    right_angle += !CrossingKeepsIds(seed, 2.0, {0, 0}, {1.5, 0}, {5, -5.6}, {0, 1.5});
    // At right angles through the same point at the same time (t = 10/3 s): the detections
    // coincide for several frames and only the predicted velocities tell the people apart.
    coincident += !CrossingKeepsIds(seed, 2.0, {0, 0}, {1.5, 0}, {5, -5}, {0, 1.5});
  }
  // Measured: 0, 1 and 6 of 100 runs; the bounds allow about twice that, no more, since the
  // runs are seeded and fixed.
  EXPECT_EQ(head_on, 0);
  EXPECT_LE(right_angle, 2);
  EXPECT_LE(coincident, 10);
}

TEST(PersonTracker, OcclusionCoastsOnTheConstantVelocityPrediction) {
  PersonTracker tracker;
  const Eigen::Vector2d p0(2, 1), v(1.2, 0.4);
  const auto walker = [&](int k) {
    const Eigen::Vector2d p = p0 + v * k * kDt_s;
    return At(p.x(), p.y(), 0.05);
  };
  for (int k = 0; k < 10; ++k) tracker.Update(k * kDt_s, {walker(k)});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  const Track before = tracker.tracks()[0];
  ASSERT_TRUE(before.confirmed);

  // Three frames without a detection: the mean moves by F(k dt) exactly (Q adds no bias), the
  // position variance grows, the track keeps its id and stays confirmed.
  double variance_m2 = before.covariance(0, 0);
  for (int miss = 1; miss <= 3; ++miss) {
    tracker.Update((9 + miss) * kDt_s, {});
    ASSERT_EQ(tracker.tracks().size(), 1u);
    const Track& t = tracker.tracks()[0];
    EXPECT_EQ(t.id, before.id);
    EXPECT_EQ(t.misses, miss);
    EXPECT_TRUE(t.confirmed);
    EXPECT_LT((t.state - CvTransition(miss * kDt_s) * before.state).norm(), 1e-12);
    EXPECT_GT(t.covariance(0, 0), variance_m2);
    variance_m2 = t.covariance(0, 0);
  }

  // The person reappears where the walk puts them: the same track takes the detection.
  tracker.Update(13 * kDt_s, {walker(13)});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].id, before.id);
  EXPECT_EQ(tracker.tracks()[0].misses, 0);
  EXPECT_EQ(tracker.tracks()[0].hits, 11);
  EXPECT_EQ(tracker.tracks()[0].age, 14);
}

// A tracker after `hits` updates seeing one person standing at (2, 0), then `misses` empty
// updates.
PersonTracker AfterHitsThenMisses(const TrackerConfig& config, int hits, int misses) {
  PersonTracker tracker(config);
  int k = 0;
  for (; k < hits; ++k) tracker.Update(k * kDt_s, {At(2, 0, 0.05)});
  for (; k < hits + misses; ++k) tracker.Update(k * kDt_s, {});
  return tracker;
}

TEST(PersonTracker, DeletionAfterConsecutiveMisses) {
  const TrackerConfig defaults;
  // Confirmed: alive with 4 misses, deleted at the 5th.
  EXPECT_EQ(AfterHitsThenMisses(defaults, 6, 4).tracks().at(0).misses, 4);
  EXPECT_TRUE(AfterHitsThenMisses(defaults, 6, 5).tracks().empty());
  // Tentative (3 of 5): after 2 misses one hit short of a window with 3 hits is still possible
  // (H M M H H); after 3 consecutive misses no window of 5 holding the birth has 3 hits.
  EXPECT_EQ(AfterHitsThenMisses(defaults, 1, 2).tracks().at(0).misses, 2);
  EXPECT_TRUE(AfterHitsThenMisses(defaults, 1, 3).tracks().empty());
  EXPECT_TRUE(AfterHitsThenMisses(defaults, 2, 3).tracks().empty());
  // Configured limits.
  TrackerConfig strict;
  strict.tentative_max_misses = 1;
  strict.confirmed_max_misses = 2;
  EXPECT_TRUE(AfterHitsThenMisses(strict, 1, 1).tracks().empty());
  EXPECT_EQ(AfterHitsThenMisses(strict, 6, 1).tracks().at(0).misses, 1);
  EXPECT_TRUE(AfterHitsThenMisses(strict, 6, 2).tracks().empty());
}

// The confirmed flag after each update of a pattern of hits (true) and misses at one place.
std::vector<bool> ConfirmedAfterEach(const std::vector<bool>& pattern, double* confirmed_time_s) {
  PersonTracker tracker;
  std::vector<bool> confirmed;
  for (size_t k = 0; k < pattern.size(); ++k) {
    tracker.Update(k * kDt_s, pattern[k] ? std::vector<GroundDetection>{At(2, 0, 0.05)}
                                         : std::vector<GroundDetection>{});
    confirmed.push_back(!tracker.tracks().empty() && tracker.tracks()[0].confirmed);
  }
  if (!tracker.tracks().empty()) *confirmed_time_s = tracker.tracks()[0].confirmed_time_s;
  return confirmed;
}

TEST(PersonTracker, ConfirmationAtTheThirdHitOfFive) {
  double t_s = -1;
  // H H H: confirmed at exactly the third update.
  EXPECT_EQ(ConfirmedAfterEach({1, 1, 1}, &t_s), (std::vector<bool>{0, 0, 1}));
  EXPECT_DOUBLE_EQ(t_s, 2 * kDt_s);
  // H M H M H: the third hit falls in the first window of five.
  EXPECT_EQ(ConfirmedAfterEach({1, 0, 1, 0, 1}, &t_s), (std::vector<bool>{0, 0, 0, 0, 1}));
  EXPECT_DOUBLE_EQ(t_s, 4 * kDt_s);
  // H M M H M H H: at update 6 the last five (M M H M H) hold 2 hits; at 7 (M H M H H) 3.
  EXPECT_EQ(ConfirmedAfterEach({1, 0, 0, 1, 0, 1, 1}, &t_s),
            (std::vector<bool>{0, 0, 0, 0, 0, 0, 1}));
  EXPECT_DOUBLE_EQ(t_s, 6 * kDt_s);
  // A tentative track has no confirmation time.
  PersonTracker tracker;
  tracker.Update(0, {At(2, 0, 0.05)});
  EXPECT_TRUE(std::isnan(tracker.tracks()[0].confirmed_time_s));
  EXPECT_EQ(tracker.tracks()[0].first_time_s, 0);
}

constexpr double kStandingSigma_m = 0.05;

// A tracker with one confirmed track of a person standing at (3, 1), after 5 updates.
PersonTracker StandingPerson() {
  PersonTracker tracker;
  for (int k = 0; k < 5; ++k) tracker.Update(k * kDt_s, {At(3, 1, kStandingSigma_m)});
  return tracker;
}

// A detection for the update at time_s placed d sigma from the prediction of the first track,
// along the first axis of the innovation's Cholesky factor: its Mahalanobis distance is d.
GroundDetection AtSigmas(const PersonTracker& tracker, double dt_s, double d) {
  const Eigen::Matrix2d R = kStandingSigma_m * kStandingSigma_m * Eigen::Matrix2d::Identity();
  Eigen::Vector4d x = tracker.tracks()[0].state;
  Eigen::Matrix4d P = tracker.tracks()[0].covariance;
  CvPredict(dt_s, tracker.config().accel_psd_m2ps3, &x, &P);
  const Eigen::Matrix2d L = (P.topLeftCorner<2, 2>() + R).llt().matrixL();
  return At(x.head<2>() + L * Eigen::Vector2d(d, 0), R);
}

TEST(PersonTracker, GateRejectsFarDetections) {
  // Gate d² <= 9.21, d <= 3.035: 3 sigma is taken, 3.05 and 10 sigma are not (the track misses
  // and the detection starts a new tentative track with the next id).
  for (double d : {3.0, 3.05, 10.0}) {
    PersonTracker tracker = StandingPerson();
    tracker.Update(5 * kDt_s, {AtSigmas(tracker, kDt_s, d)});
    if (d < 3.035) {
      ASSERT_EQ(tracker.tracks().size(), 1u);
      EXPECT_EQ(tracker.tracks()[0].misses, 0);
      continue;
    }
    ASSERT_EQ(tracker.tracks().size(), 2u) << d;
    EXPECT_EQ(tracker.tracks()[0].misses, 1);
    EXPECT_TRUE(tracker.tracks()[0].confirmed);
    EXPECT_EQ(tracker.tracks()[1].id, 1);
    EXPECT_FALSE(tracker.tracks()[1].confirmed);
  }
}

TEST(PersonTracker, ConfirmedTracksAreAssignedBeforeTentativeOnes) {
  // A detection 4 sigma off the standing person's prediction is gated out and starts a
  // tentative track there. The next detection, 2.9 sigma from the (coasted) confirmed track,
  // lies 0.015 m from the newborn (0.14 of its sigma of 0.11 m): on d² + ln det S alone the
  // newborn is far cheaper (0.02 - 8.83 against 8.41 - 8.27), but the confirmed track, which
  // gates it, takes it first.
  PersonTracker tracker = StandingPerson();
  tracker.Update(5 * kDt_s, {AtSigmas(tracker, kDt_s, 4.0)});
  ASSERT_EQ(tracker.tracks().size(), 2u);
  tracker.Update(6 * kDt_s, {AtSigmas(tracker, kDt_s, 2.9)});
  ASSERT_EQ(tracker.tracks().size(), 2u);
  EXPECT_EQ(tracker.tracks()[0].misses, 0);
  EXPECT_EQ(tracker.tracks()[0].hits, 6);
  EXPECT_EQ(tracker.tracks()[1].misses, 1);
}

TEST(PersonTracker, BirthVelocityCoversTheMaximumWalkingSpeed) {
  // With r, q -> 0 a walker at speed v from a birth has d² = gate (v / v_max)² at the next
  // update (the velocity variance is v_max² / gate): 0.98 v_max is taken, 1.05 v_max is not.
  TrackerConfig config;
  config.accel_psd_m2ps3 = 1e-9;
  for (double fraction : {0.98, 1.05}) {
    PersonTracker tracker(config);
    const double step_m = fraction * config.max_walking_speed_mps * kDt_s;
    tracker.Update(0, {At(0, 0, 1e-5)});
    tracker.Update(kDt_s, {At(step_m * 0.6, step_m * 0.8, 1e-5)});
    EXPECT_EQ(tracker.tracks().size(), fraction < 1 ? 1u : 2u) << fraction;
  }
}

// Three walkers and uniform clutter over 20 x 20 m, seeded.
std::vector<GroundDetection> BusyFrame(int k) {
  core::Rng rng(5, core::Stream::kDataset, static_cast<uint64_t>(k));
  std::vector<GroundDetection> frame;
  const double t = k * kDt_s;
  frame.push_back(At(1 + 1.3 * t, 2, 0.1));
  frame.push_back(At(15 - 1.1 * t, 4 + 0.2 * t, 0.1));
  frame.push_back(At(8, 0.5 * t, 0.1));
  for (int c = 0; c < 4; ++c) frame.push_back(At(rng.Uniform(0, 20), rng.Uniform(0, 20), 0.2));
  return frame;
}

TEST(PersonTracker, DeterministicWithMonotonicIds) {
  PersonTracker a, b;
  int max_id_seen = -1;
  for (int k = 0; k < 100; ++k) {
    const int max_before = max_id_seen;
    a.Update(k * kDt_s, BusyFrame(k));
    b.Update(k * kDt_s, BusyFrame(k));
    ASSERT_EQ(a.tracks().size(), b.tracks().size());
    for (size_t i = 0; i < a.tracks().size(); ++i) {
      const Track &ta = a.tracks()[i], &tb = b.tracks()[i];
      EXPECT_EQ(ta.id, tb.id);
      EXPECT_EQ(ta.state, tb.state);  // bit for bit
      EXPECT_EQ(ta.covariance, tb.covariance);
      EXPECT_EQ(ta.hit_history, tb.hit_history);
      if (i > 0) {
        EXPECT_GT(ta.id, a.tracks()[i - 1].id);
      }
      // A track is either older than this update or has an id never given before.
      if (ta.age == 1) {
        EXPECT_GT(ta.id, max_before);
      }
      max_id_seen = std::max(max_id_seen, ta.id);
    }
  }
  // The three walkers are confirmed with the ids of their births at the first update.
  int confirmed_from_start = 0;
  for (const Track& t : a.tracks()) confirmed_from_start += t.confirmed && t.first_time_s == 0;
  EXPECT_EQ(confirmed_from_start, 3);
}

TEST(PersonTracker, RejectsBadInput) {
  PersonTracker tracker;
  tracker.Update(1.0, {At(0, 0, 0.1)});
  EXPECT_THROW(tracker.Update(0.5, {}), core::Error);
  EXPECT_THROW(tracker.Update(std::nan(""), {}), core::Error);
  Eigen::Matrix2d indefinite;
  indefinite << 1, 0, 0, -1;
  EXPECT_THROW(tracker.Update(1.1, {At(Eigen::Vector2d(0, 0), indefinite)}), core::Error);
  Eigen::Matrix2d asymmetric;
  asymmetric << 1, 0.5, 0, 1;
  EXPECT_THROW(tracker.Update(1.1, {At(Eigen::Vector2d(0, 0), asymmetric)}), core::Error);
  EXPECT_THROW(tracker.Update(1.1, {At(std::nan(""), 0, 0.1)}), core::Error);
  EXPECT_THROW(tracker.Update(1.1, {At(0, 0, 0)}), core::Error);  // zero covariance
  // A repeated time is allowed (no prediction).
  EXPECT_NO_THROW(tracker.Update(1.0, {At(0, 0, 0.1)}));
}

}  // namespace
}  // namespace tofir::detector
