#pragma once
/// The Odeint peer: the same model as podia, written the way a user of Boost.Odeint would
/// write it -- one instance at a time, a per-instance right-hand side in plain doubles,
/// boost::numeric::odeint::runge_kutta4 for the step, and every mode change and detachment
/// handled at step ends only (docs/model.md §6: the first-order scheme). It is the one separate
/// implementation of the physics podia allows (docs/design.md, rule 1): a comparison, never a source.
/// It reuses podia's Model, the flat terrain and the initial state (initial_instance).
///
///   state s = (x, y, beta, x', y', beta', W)
///   mu x''   = -c_x x'    + sum_n F_n v_n.x / l_n
///   mu y''   = -c_y y'    + sum_n F_n v_n.y / l_n - mg
///   I beta'' = -c_b beta' + sum_n (P_n - (x, y)) x (F_n v_n / l_n)
///   W'       = sum_n F_a,n (v_n . dP_n/dt) / l_n
///   F_n = F_a,n - k_p (l_n - l_o),  F_a = +F_max Phi(l - l_min) (push) or -F_max Phi(l_max - l) (pull)
/// After each step: a body point on the ground fails the run; an attached foot with
/// l > l_max detaches (and with tau = 0 replants at once along the swing ray); an attached
/// foot in the wrong mode switches (pull when e sin theta > 0); a detached foot whose
/// recovery is over replants when its ray lands within l_max.
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <vector>

#include "kernels/event_kind.hpp"
#include "kernels/instance.hpp"
#include "kernels/params.hpp"

namespace podia::bench {

class OdeintPeer {
 public:
  using state_type = std::array<double, 7>;

  OdeintPeer(const Model& m, const Instance& init, double beta_max = 0.5)
      : m_(m),
        beta_max_(beta_max),
        gx_(init.gx),
        gy_(init.gy),
        mode_(init.mode),
        att_(init.att),
        ready_(init.ready),
        fmax_(init.fmax),
        t_(init.t),
        alive_(init.alive > 0.5) {
    s_ = {init.body.x, init.body.y, init.body.beta, init.body.vx, init.body.vy, init.body.w, init.body.W};
    for (int n = 0; n < m.feet; ++n) dn_.push_back(m.offset(n));
    inv_I_ = m.inertia() > 0 ? 1.0 / m.inertia() : 0.0;
  }

  /// The right-hand side, as Odeint calls it.
  void operator()(const state_type& s, state_type& ds, double /*t*/) const {
    const double cb = std::cos(s[2]), sb = std::sin(s[2]);
    double fx = 0, fy = 0, torque = 0, power = 0;
    for (int n = 0; n < m_.feet; ++n) {
      if (att_[n] < 0.5) continue;
      const double ox = dn_[n] * cb, oy = dn_[n] * sb;
      const double vx = s[0] + ox - gx_[n], vy = s[1] + oy - gy_[n];
      const double l = std::sqrt(vx * vx + vy * vy);
      const double fa = active(l, mode_[n], fmax_[n]);
      const double F = fa - m_.kp * (l - m_.l_o);
      fx += F * vx / l;
      fy += F * vy / l;
      torque += F * (ox * vy - oy * vx) / l;
      const double dpx = s[3] - oy * s[5], dpy = s[4] + ox * s[5];
      power += fa * (vx * dpx + vy * dpy) / l;
    }
    const double mu = m_.mu();
    ds = {s[3],
          s[4],
          s[5],
          (fx - m_.cx * s[3]) / mu,
          (fy - m_.cy * s[4] - m_.mg) / mu,
          (torque - m_.cb * s[5]) * inv_I_,
          power};
  }

  /// One RK4 step of length dt, then the step-end events; `on_event(t, foot, kind)`.
  template <class OnEvent>
  void step(double dt, OnEvent&& on_event) {
    if (!alive_) return;
    const state_type before = s_;
    rk_.do_step(std::ref(*this), s_, t_, dt);
    t_ += dt;
    for (double v : s_)
      if (!std::isfinite(v)) {
        s_ = before;
        fail(fail_nonfinite);
        return;
      }
    const double cb = std::cos(s_[2]), sb = std::sin(s_[2]);
    for (int n = 0; n < m_.feet; ++n) {
      const double px = s_[0] + dn_[n] * cb, py = s_[1] + dn_[n] * sb;
      if (py < 0) {  // a body point on the flat ground: clause (b)
        fail(fail_touch);
        on_event(t_, n, EventKind::touch);
        return;
      }
      const double vx = px - gx_[n], vy = py - gy_[n];
      const double l = std::sqrt(vx * vx + vy * vy);
      if (att_[n] > 0.5) {
        if (l > m_.l_max) {
          att_[n] = 0;
          ready_[n] = t_ + m_.tau;
          on_event(t_, n, EventKind::detach);
          if (m_.tau <= 0) plant(n, px, py, on_event);
        } else if (mode_[n] * m_.direction * (-vx / l) > 0) {  // wrong mode for e sin theta
          mode_[n] = -mode_[n];
        }
      } else if (t_ + 1e-9 >= ready_[n]) {
        plant(n, px, py, on_event);
      }
    }
    if (std::abs(s_[2]) > beta_max_) fail(fail_tilt);
  }

  const state_type& state() const { return s_; }
  double t() const { return t_; }
  bool alive() const { return alive_; }
  int failure() const { return fail_; }
  double fail_time() const { return fail_time_; }
  const Model& model() const { return m_; }
  /// Foot n's angle from the vertical (the swing angle for a detached foot), at body point P_n.
  double theta(int n) const {
    if (att_[n] < 0.5) return m_.direction * m_.dtheta;
    const double px = s_[0] + dn_[n] * std::cos(s_[2]), py = s_[1] + dn_[n] * std::sin(s_[2]);
    return std::atan2(gx_[n] - px, py - gy_[n]);
  }
  /// The lowest body point's height above the flat ground.
  double clearance() const {
    double low = 1e30;
    for (int n = 0; n < m_.feet; ++n) low = std::min(low, s_[1] + dn_[n] * std::sin(s_[2]));
    return low;
  }

 private:
  double active(double l, double mode, double fmax) const {
    const double L = m_.l_max - m_.l_min, Delta = m_.l_max - m_.l_c;
    auto Phi = [&](double s) {
      if (s > 0 && s < L - Delta) return s / (L - Delta);
      if (s >= L - Delta && s < L) return (L - s) / Delta;
      return 0.0;
    };
    return mode > 0 ? fmax * Phi(l - m_.l_min) : -fmax * Phi(m_.l_max - l);
  }
  /// Swing the foot to theta+ = e Delta_theta and plant it where that ray meets y = 0.
  template <class OnEvent>
  void plant(int n, double px, double py, OnEvent& on_event) {
    const double lp = py / std::cos(m_.dtheta);
    if (!(lp <= m_.l_max + 1e-9)) return;  // no ground within reach: stays detached
    gx_[n] = px + m_.direction * lp * std::sin(m_.dtheta);
    gy_[n] = 0;
    att_[n] = 1;
    mode_[n] = m_.direction * (px - gx_[n]) < 0 ? -1.0 : 1.0;
    on_event(t_, n, EventKind::attach);
  }
  void fail(int why) {
    alive_ = false;
    fail_ = why;
    fail_time_ = t_;
  }

  Model m_;
  double beta_max_, inv_I_ = 0;
  std::vector<double> dn_, gx_, gy_, mode_, att_, ready_, fmax_;
  state_type s_{};
  double t_ = 0;
  bool alive_ = true;
  int fail_ = 0;
  double fail_time_ = 0;
  boost::numeric::odeint::runge_kutta4<state_type> rk_;
};

}  // namespace podia::bench
