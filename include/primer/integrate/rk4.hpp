#pragma once
// Classical fixed-step fourth-order Runge-Kutta, generic over the state type: any type with
// + and scalar * (Eigen vectors, fixed or dynamic, double or AutoDiff). The workspace variant
// reuses its stage buffers so stepping a dynamic-size Eigen state does not allocate.
#include <utility>

namespace primer {

/// One RK4 step of x' = f(t, x) from (t, x) with step h.
template <class State, class F>
State rk4Step(F&& f, double t, const State& x, double h) {
  const State k1 = f(t, x);
  const State k2 = f(t + 0.5 * h, State(x + (0.5 * h) * k1));
  const State k3 = f(t + 0.5 * h, State(x + (0.5 * h) * k2));
  const State k4 = f(t + h, State(x + h * k3));
  return State(x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
}

/// RK4 with preallocated stages for Eigen states; f(t, x, dx) writes the derivative into dx.
template <class State>
struct Rk4 {
  State k1, k2, k3, k4, tmp;
  explicit Rk4(const State& like) : k1(like), k2(like), k3(like), k4(like), tmp(like) {}
  template <class F>
  void step(F&& f, double t, State& x, double h) {
    f(t, x, k1);
    tmp = x + (0.5 * h) * k1;
    f(t + 0.5 * h, tmp, k2);
    tmp = x + (0.5 * h) * k2;
    f(t + 0.5 * h, tmp, k3);
    tmp = x + h * k3;
    f(t + h, tmp, k4);
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
};

}  // namespace primer
