#pragma once
// Fixed-step RK4 simulation of a hybrid system (flow, guard, jump map), generic over the system.
//
// A system type provides
//   void   flow(double t, const Eigen::VectorXd& x, Eigen::VectorXd& dx);   // ẋ = f(t, x)
//   double guard(double t, const Eigen::VectorXd& x);   // event when it goes from > 0 to <= 0
//   void   reset(double t, Eigen::VectorXd& x);          // jump map x⁺ = Δ(x⁻), in place
//   void   afterStep(double t, const Eigen::VectorXd& x); // once per accepted step (logging,
//                                                         // control-rate updates)
// and optionally `Status status() const` and `std::string message() const`: a status other than
// Ok stops the run after the step in which it appeared (e.g. a controller that lost rank).
// The system decides when its guard is armed (return a positive value while it is not).
//
// An event inside a step is located by re-integrating the partial step from the step's start
// with a shorter RK4 step τ and solving guard(t + τ, x(τ)) = 0 for τ (Illinois regula falsi with
// bisection safeguard) until the bracket is below SimOptions::event_tol; the state at the
// non-positive end of the bracket is handed to afterStep and then to reset. The integration grid
// restarts at the event time.
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "primer/model/config.hpp"
#include "primer/model/errors.hpp"
#include "primer/model/status.hpp"
#include "primer/integrate/rk4.hpp"

namespace primer {

struct SimOptions {
  double event_tol = 1e-12;   ///< width of the bracket (s) at which an event is accepted
  int max_events = -1;        ///< stop after this many events (< 0: no limit)
  double state_bound = 1e6;   ///< |x_i| above this counts as divergence
  int max_event_iterations = 200;
};

enum class StopReason {
  EndTime,    ///< reached t_end
  MaxEvents,  ///< SimOptions::max_events events happened
  Diverged,   ///< the state became non-finite or left the bound
  SystemStop  ///< the system reported a status other than Ok
};

PRIMER_INLINE const char* toString(StopReason r);

struct SimResult {
  Status status = Status::Ok;
  StopReason reason = StopReason::EndTime;
  std::string message;  ///< diagnostic when status != Ok
  double t = 0;         ///< final time
  Eigen::VectorXd x;    ///< final state (after the last reset, if the run ended at an event)
  std::vector<double> event_times;
  long steps = 0;       ///< accepted steps (partial steps to events included)
};

namespace detail {
template <class T, class = void>
struct HasStatus : std::false_type {};
template <class T>
struct HasStatus<T, std::void_t<decltype(std::declval<const T&>().status())>> : std::true_type {};
template <class T, class = void>
struct HasMessage : std::false_type {};
template <class T>
struct HasMessage<T, std::void_t<decltype(std::declval<const T&>().message())>> : std::true_type {};

template <class Sys>
Status systemStatus(const Sys& s) {
  if constexpr (HasStatus<Sys>::value) return s.status();
  else return Status::Ok;
}
template <class Sys>
std::string systemMessage(const Sys& s) {
  if constexpr (HasMessage<Sys>::value) return s.message();
  else return {};
}
}  // namespace detail

/// Preallocated hybrid integrator; reuse one across runs to avoid allocation.
class HybridSimulator {
 public:
  PRIMER_INLINE explicit HybridSimulator(Eigen::Index n);

  template <class Sys>
  SimResult run(Sys& sys, const Eigen::VectorXd& x0, double t0, double t_end, double h,
                const SimOptions& opt = {}) {
    SimResult res;
    if (x0.size() != x_.size())
      throw InputError("simulate: state has size " + std::to_string(x0.size()) +
                       ", simulator was sized for " + std::to_string(x_.size()));
    if (!(h > 0) || !std::isfinite(h) || !std::isfinite(t0) || !std::isfinite(t_end))
      throw InputError("simulate: step and times must be finite with h > 0");
    auto flow = [&sys](double t, const Eigen::VectorXd& x, Eigen::VectorXd& dx) { sys.flow(t, x, dx); };
    // A diverged state often has a cause the system knows (a singular mass matrix, a controller
    // fault): append the system's status and message to the divergence diagnostic.
    auto withCause = [&sys](SimResult& r) {
      const Status ss = detail::systemStatus(sys);
      if (ss == Status::Ok) return;
      r.message += std::string("; the system reports: ") + toString(ss);
      const std::string m = detail::systemMessage(sys);
      if (!m.empty()) r.message += " (" + m + ")";
    };
    x_ = x0;
    double t = t0;
    res.t = t;
    if (!checkState(x_, t, opt.state_bound, res)) {
      withCause(res);
      res.x = x_;
      return res;
    }
    double g0 = sys.guard(t, x_);
    const double t_eps = 1e-12 * std::max(1.0, std::abs(t_end));
    while (t < t_end - t_eps) {
      const double hk = std::min(h, t_end - t);
      xb_ = x_;
      rk_.step(flow, t, xb_, hk);
      double t_new = t + hk;
      double g1 = sys.guard(t_new, xb_);
      bool event = g0 > 0 && g1 <= 0;
      if (event) {
        // Locate the crossing on the partial step τ ∈ (0, hk]: g(τa) > 0 >= g(τb).
        double ta = 0, tb = hk, ga = g0, gb = g1;
        int side = 0;
        for (int it = 0; it < opt.max_event_iterations && tb - ta > opt.event_tol; ++it) {
          double tm = (ga * tb - gb * ta) / (ga - gb);  // regula falsi
          if (!(tm > ta && tm < tb) || it % 4 == 3) tm = 0.5 * (ta + tb);  // safeguard
          xt_ = x_;
          rk_.step(flow, t, xt_, tm);
          const double gm = sys.guard(t + tm, xt_);
          if (gm > 0) {
            ta = tm;
            ga = gm;
            if (side == 1) gb *= 0.5;  // Illinois: halve the stale end
            side = 1;
          } else {
            tb = tm;
            gb = gm;
            xb_ = xt_;
            if (side == -1) ga *= 0.5;
            side = -1;
          }
        }
        t_new = t + tb;
      }
      x_ = xb_;
      t = t_new;
      ++res.steps;
      if (!checkState(x_, t, opt.state_bound, res)) {
        withCause(res);
        break;
      }
      sys.afterStep(t, x_);
      if (detail::systemStatus(sys) != Status::Ok) {
        res.status = detail::systemStatus(sys);
        res.reason = StopReason::SystemStop;
        std::ostringstream os;
        os << "system stopped at t = " << t << ": " << toString(res.status);
        const std::string m = detail::systemMessage(sys);
        if (!m.empty()) os << " (" << m << ")";
        res.message = os.str();
        break;
      }
      if (event) {
        sys.reset(t, x_);
        res.event_times.push_back(t);
        if (!checkState(x_, t, opt.state_bound, res)) {
          withCause(res);
          break;
        }
        if (detail::systemStatus(sys) != Status::Ok) {
          res.status = detail::systemStatus(sys);
          res.reason = StopReason::SystemStop;
          res.message = "system stopped in its reset map at t = " + std::to_string(t) + ": " +
                        toString(res.status) + " " + detail::systemMessage(sys);
          break;
        }
        if (opt.max_events >= 0 && int(res.event_times.size()) >= opt.max_events) {
          res.reason = StopReason::MaxEvents;
          break;
        }
        g0 = sys.guard(t, x_);
      } else {
        g0 = g1;
      }
    }
    res.t = t;
    res.x = x_;
    return res;
  }

 private:
  PRIMER_INLINE bool checkState(const Eigen::VectorXd& x, double t, double bound, SimResult& res) const;

 private:
  Rk4<Eigen::VectorXd> rk_;
  Eigen::VectorXd x_, xb_, xt_;
};

/// One-shot helper: simulate `sys` from (t0, x0) to t_end with step h.
template <class Sys>
SimResult simulate(Sys& sys, const Eigen::VectorXd& x0, double t0, double t_end, double h,
                   const SimOptions& opt = {}) {
  HybridSimulator sim(x0.size());
  return sim.run(sys, x0, t0, t_end, h, opt);
}

#if PRIMER_DEFINITIONS

PRIMER_INLINE const char* toString(StopReason r) {
  switch (r) {
    case StopReason::EndTime: return "end time reached";
    case StopReason::MaxEvents: return "maximum number of events reached";
    case StopReason::Diverged: return "diverged";
    case StopReason::SystemStop: return "stopped by the system";
  }
  return "unknown";
}

PRIMER_INLINE HybridSimulator::HybridSimulator(Eigen::Index n)
    : rk_(Eigen::VectorXd::Zero(n)), x_(n), xb_(n), xt_(n) {}

PRIMER_INLINE bool HybridSimulator::checkState(const Eigen::VectorXd& x, double t, double bound, SimResult& res) const {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x(i)) || std::abs(x(i)) > bound) {
      res.status = Status::Diverged;
      res.reason = StopReason::Diverged;
      std::ostringstream os;
      os << "state component " << i << " is " << x(i) << " at t = " << t
         << (std::isfinite(x(i)) ? " (exceeds the bound " : " (non-finite; bound ")
         << bound << ")";
      res.message = os.str();
      return false;
    }
  }
  return true;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
