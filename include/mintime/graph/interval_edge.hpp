#pragma once
// mintime/graph/interval_edge.hpp — the shooting edge over (s_k, u_k, ΔT_k, s_{k+1}).
//
//   IntervalEdge<Rocket> edge(&s[k], &u[k], &dT[k], &s[k + 1], /*first_row=*/3 * k, checks, bounded);
//   edge.declare(jacobian_builder, hessian_builder);     // once, at set-up
//   edge.evaluate(plant, Integrator::RK4, 50, DerivativeOrder::Second, Derivatives::Exact);
//   edge.constraints(g);  edge.jacobian(jac_values);
//   edge.compute_hessian(lambda);  edge.add_hessian(hess_values);
//
// Rows, in order: continuity s_{k+1} - Φ(s_k, u_k, ΔT_k) = 0 (nx rows), then for every
// interior check point the bounded state components x_i(t_k + l·ΔT_k/(checks+1)) within
// their bounds (the paper's Remark 1), then the plant's path constraints h(x, u_k) (nh rows
// per point, model.hpp) at s_k, at every interior check point and at the end state: u_k acts
// on the whole interval, so a node between two intervals is checked with both controls. The Jacobian block
// w.r.t. z = [s_k, u_k, ΔT_k] and the Hessian block over z are fixed-size; fixed components of a vertex are
// simply skipped.
//
// A path row at a point whose state is x_p(z) has ∇_z h = ∂h/∂x ∂x_p/∂z + ∂h/∂u ∂u/∂z and
// ∇²_z h = Mᵀ ∇²h M + Σ_i ∂h/∂x_i ∇²x_{p,i}, with M = ∂(x_p, u)/∂z: the second term is a
// multiplier-weighted state Hessian, which the second-order adjoint takes as extra weights on
// the point, so path constraints cost one more backward sweep term, not another integration.

#include <vector>

#include "../derivatives/interval_derivatives.hpp"
#include "../derivatives/path_derivatives.hpp"
#include "../derivatives/second_order_adjoint.hpp"
#include "../integrators/lockstep.hpp"
#include "sparsity.hpp"
#include "vertex.hpp"

namespace mintime {

template <class Plant>
class IntervalEdge {
 public:
  static constexpr int nx = Plant::nx;
  static constexpr int nu = Plant::nu;
  static constexpr int nz = nx + nu + 1;
  static constexpr int nh = path_count<Plant>;
  static constexpr int L = nx + nu;
  using Eval = IntervalEvaluation<Plant>;
  using Z = typename Eval::Z;

  IntervalEdge(const Vertex<nx>* from, const Vertex<nu>* control, const Vertex<1>* length,
               const Vertex<nx>* to, int first_row, int interior_checks,
               const std::vector<int>& checked_components)
      : from_(from),
        control_(control),
        length_(length),
        to_(to),
        first_row_(first_row),
        checked_(&checked_components),
        eval_(interior_checks),
        check_weights_(static_cast<std::size_t>(interior_checks), StateOf<Plant>::Zero()),
        path_(nh == 0 ? 0 : static_cast<std::size_t>(interior_checks + 2)) {
    // A start node without free components (the first interval's s_0) needs no derivative
    // columns: the jets then carry [u, ΔT] only.
    for (int i = 0; i < nx; ++i) fixed_start_ = fixed_start_ && !from_->is_free(i);
  }

  /// Number of constraint rows this edge owns.
  int rows() const { return check_rows_end() + static_cast<int>(path_.size()) * nh; }
  int first_row() const { return first_row_; }
  const Eval& evaluation() const { return eval_; }

  /// Decision-vector index of local z component j, or -1 if that component is fixed.
  int column(int j) const {
    if (j < nx) return from_->index[static_cast<std::size_t>(j)];
    if (j < nx + nu) return control_->index[static_cast<std::size_t>(j - nx)];
    return length_->index[0];
  }

  Z z() const {
    Z z;
    z << from_->value, control_->value, length_->value;
    return z;
  }

  /// Records every structural non-zero of this edge and keeps the slots.
  void declare(SparsityBuilder& jacobian, SparsityBuilder& hessian) {
    jac_z_.assign(static_cast<std::size_t>(rows()), {});
    for (int r = 0; r < rows(); ++r)
      for (int j = 0; j < nz; ++j)
        jac_z_[static_cast<std::size_t>(r)][static_cast<std::size_t>(j)] =
            column(j) >= 0 ? jacobian.add(first_row_ + r, column(j)) : -1;
    for (int i = 0; i < nx; ++i)
      jac_next_[static_cast<std::size_t>(i)] =
          to_->is_free(i) ? jacobian.add(first_row_ + i, to_->index[static_cast<std::size_t>(i)]) : -1;
    for (int a = 0; a < nz; ++a)
      for (int b = 0; b <= a; ++b) {
        const int ca = column(a), cb = column(b);
        hess_[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] =
            (ca >= 0 && cb >= 0) ? hessian.add(std::max(ca, cb), std::min(ca, cb)) : -1;
      }
  }

  /// Exact second order through the second-order adjoint (compute_hessian then sweeps back with
  /// the multipliers) once z has 5 or more components: there a jet's Hessian, nz(nz+1)/2
  /// entries per operation, dominates. Below that a jet is as fast in whole solves: timed
  /// alone the adjoint wins there too, but inside a solve its tape, read back in
  /// compute_hessian after the other intervals, no longer sits in the cache.
  static constexpr bool kAdjointHessians = nz >= 5;

  /// Integrates the interval at the current vertex values; false on NaN/Inf. A fixed start
  /// keeps the Jet2 pass: over [u, ΔT] alone it is cheaper than tangents over all of z.
  bool evaluate(const Plant& plant, Integrator method, int substeps, DerivativeOrder order,
                Derivatives mode) {
    hessian_by_adjoint_ =
        kAdjointHessians && order == DerivativeOrder::Second && mode == Derivatives::Exact && !fixed_start_;
    const bool ok = hessian_by_adjoint_
                        ? adjoint_.forward(plant, method, substeps, z(), eval_)
                        : evaluate_interval(plant, method, substeps, z(), order, mode, eval_, fixed_start_);
    return evaluate_path_points(plant, order != DerivativeOrder::Values) && ok;
  }

  /// Values only of `count` (1 .. kLockstepLanes) consecutive edges, integrated in lockstep
  /// (the same numbers as evaluate(..., Values, ...), faster: see integrators/lockstep.hpp).
  /// False on NaN/Inf.
  static bool evaluate_values(const Plant& plant, Integrator method, int substeps, IntervalEdge* edges,
                              int count) {
    StateOf<Plant> x[kLockstepLanes];
    ControlOf<Plant> u[kLockstepLanes];
    double dt[kLockstepLanes];
    for (int l = 0; l < count; ++l) {
      x[l] = edges[l].from_->value;
      u[l] = edges[l].control_->value;
      dt[l] = edges[l].length_->value[0];
    }
    integrate_in_lockstep(plant, method, count, x, u, dt, substeps, edges[0].eval_.interior_checks(),
                          [&](int lane, int point, const StateOf<Plant>& xs) {
                            edges[lane].eval_.checks[static_cast<std::size_t>(point)].x = xs;
                          });
    bool ok = true;
    for (int l = 0; l < count; ++l) {
      Eval& e = edges[l].eval_;
      e.end.x = x[l];
      ok = ok && x[l].allFinite();
      for (const auto& c : e.checks) ok = ok && c.x.allFinite();
      ok = edges[l].evaluate_path_points(plant, false) && ok;
    }
    return ok;
  }

  /// Writes this edge's constraint values into g (global row indexing).
  void constraints(double* g) const {
    for (int i = 0; i < nx; ++i) g[first_row_ + i] = to_->value[i] - eval_.end.x[i];
    int r = first_row_ + nx;
    for (const auto& point : eval_.checks)
      for (int c : *checked_) g[r++] = point.x[c];
    for (const auto& at : path_)
      for (int q = 0; q < nh; ++q) g[r++] = at.h[q];
  }

  /// Bounds of this edge's rows: continuity rows are equalities, check rows the state bounds,
  /// path rows the path bounds.
  template <class State, class PathBound>
  void constraint_bounds(const State& state_lower, const State& state_upper, const PathBound& path_lower,
                         const PathBound& path_upper, double* lo, double* hi) const {
    for (int i = 0; i < nx; ++i) lo[first_row_ + i] = hi[first_row_ + i] = 0.0;
    int r = first_row_ + nx;
    for (int p = 0; p < eval_.interior_checks(); ++p)
      for (int c : *checked_) {
        lo[r] = state_lower[c];
        hi[r] = state_upper[c];
        ++r;
      }
    for (std::size_t p = 0; p < path_.size(); ++p)
      for (int q = 0; q < nh; ++q) {
        lo[r] = path_lower[q];
        hi[r] = path_upper[q];
        ++r;
      }
  }

  /// Writes this edge's Jacobian values into their slots.
  void jacobian(double* values) const {
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < nz; ++j) {
        const int slot = jac_z_[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
        if (slot >= 0) values[slot] = -eval_.end.jac(i, j);
      }
      if (jac_next_[static_cast<std::size_t>(i)] >= 0) values[jac_next_[static_cast<std::size_t>(i)]] = 1.0;
    }
    int r = nx;
    for (const auto& point : eval_.checks)
      for (int c : *checked_) {
        for (int j = 0; j < nz; ++j) {
          const int slot = jac_z_[static_cast<std::size_t>(r)][static_cast<std::size_t>(j)];
          if (slot >= 0) values[slot] = point.jac(c, j);
        }
        ++r;
      }
    if constexpr (nh > 0) {
      for (std::size_t p = 0; p < path_.size(); ++p) {
        const auto M = path_map(static_cast<int>(p));
        for (int q = 0; q < nh; ++q) {
          const Eigen::Matrix<double, 1, nz> row = path_[p].grad.row(q) * M;
          for (int j = 0; j < nz; ++j) {
            const int slot = jac_z_[static_cast<std::size_t>(r)][static_cast<std::size_t>(j)];
            if (slot >= 0) values[slot] = row(j);
          }
          ++r;
        }
      }
    }
  }

  /// ∂g/∂s_k of this edge's rows (rows() x nx) into S, from `full`: this interval evaluated at
  /// the current point with derivatives in every z column (evaluate_interval with
  /// fixed_start = false). The path rows use the gradients of the last evaluate() with
  /// derivatives. A fixed start (s_0) has no columns in the Jacobian, but a real-time
  /// iteration needs how the rows move with it (solvers/native/native_solver.hpp).
  template <class Out>
  void start_jacobian(const Eval& full, Out& S) const {
    S.setZero();
    for (int i = 0; i < nx; ++i) S.row(i) = -full.end.jac.row(i).template head<nx>();
    int r = nx;
    for (const auto& point : full.checks)
      for (int c : *checked_) S.row(r++) = point.jac.row(c).template head<nx>();
    if constexpr (nh > 0) {
      for (std::size_t p = 0; p < path_.size(); ++p) {
        Eigen::Matrix<double, nx, nx> dx = Eigen::Matrix<double, nx, nx>::Identity();  // ∂x_p/∂s_k
        if (p > 0)
          dx = (static_cast<int>(p) <= eval_.interior_checks() ? full.checks[p - 1].jac : full.end.jac)
                   .template leftCols<nx>();
        for (int q = 0; q < nh; ++q) S.row(r++) = path_[p].grad.row(q).template head<nx>() * dx;
      }
    }
  }

  /// Σ_r lambda_r ∇²g_r over this edge's rows, kept in the edge for add_hessian(values);
  /// false on NaN/Inf. Touches only this edge, so the NLP runs it for all edges at once on
  /// a ParallelFor.
  bool compute_hessian(const double* lambda) {
    if (hessian_by_adjoint_) {
      StateOf<Plant> w_end = -Eigen::Map<const StateOf<Plant>>(lambda + first_row_);
      int r = first_row_ + nx;
      for (auto& w : check_weights_) {
        if (nh > 0) w.setZero();
        for (int c : *checked_) w[c] = lambda[r++];
      }
      if constexpr (nh > 0) {
        // The path rows' state-curvature terms as extra weights on their points.
        for (std::size_t p = 1; p < path_.size(); ++p) {
          const StateOf<Plant> w = path_weights(static_cast<int>(p), lambda);
          if (static_cast<int>(p) <= eval_.interior_checks()) check_weights_[p - 1] += w;
          else w_end += w;
        }
      }
      if (!adjoint_.hessian(w_end, check_weights_.data(), hessian_)) return false;
      if constexpr (nh > 0) {
        add_path_curvature(lambda);
        return hessian_.allFinite();
      }
      return true;
    }
    hessian_.setZero();
    for (int i = 0; i < nx; ++i)
      hessian_.noalias() -= lambda[first_row_ + i] * eval_.end.hess[static_cast<std::size_t>(i)];
    int r = first_row_ + nx;
    for (const auto& point : eval_.checks)
      for (int c : *checked_) hessian_.noalias() += lambda[r++] * point.hess[static_cast<std::size_t>(c)];
    if constexpr (nh > 0) {
      for (std::size_t p = 1; p < path_.size(); ++p) {
        const StateOf<Plant> w = path_weights(static_cast<int>(p), lambda);
        const auto& point = static_cast<int>(p) <= eval_.interior_checks() ? eval_.checks[p - 1] : eval_.end;
        for (int i = 0; i < nx; ++i)
          if (w[i] != 0.0) hessian_.noalias() += w[i] * point.hess[static_cast<std::size_t>(i)];
      }
      add_path_curvature(lambda);
    }
    return true;  // evaluate() already tested every stored Hessian entry
  }

  /// Adds the block of the last compute_hessian() into the lower-triangle Hessian slots
  /// (serially: on the uniform grid every edge writes the shared ΔT's slot).
  void add_hessian(double* values) const {
    for (int a = 0; a < nz; ++a)
      for (int b = 0; b <= a; ++b) {
        const int slot = hess_[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)];
        if (slot >= 0) values[slot] += hessian_(a, b);
      }
  }

 private:
  /// Rows before the path rows.
  int check_rows_end() const { return nx + eval_.interior_checks() * static_cast<int>(checked_->size()); }

  /// The state at path point p: s_k, the interior check points, the end state.
  const StateOf<Plant>& path_state(int p) const {
    if (p == 0) return from_->value;
    if (p <= eval_.interior_checks()) return eval_.checks[static_cast<std::size_t>(p - 1)].x;
    return eval_.end.x;
  }

  /// M = ∂(x_p, u_k)/∂z at path point p (L x nz).
  Eigen::Matrix<double, L, nz> path_map(int p) const {
    Eigen::Matrix<double, L, nz> M = Eigen::Matrix<double, L, nz>::Zero();
    if (p == 0) M.template leftCols<nx>().template topRows<nx>().setIdentity();
    else
      M.template topRows<nx>() =
          p <= eval_.interior_checks() ? eval_.checks[static_cast<std::size_t>(p - 1)].jac : eval_.end.jac;
    M.template block<nu, nu>(nx, nx).setIdentity();
    return M;
  }

  /// Σ_q λ_q ∂h_q/∂x at path point p.
  StateOf<Plant> path_weights(int p, const double* lambda) const {
    StateOf<Plant> w = StateOf<Plant>::Zero();
    const int row = first_row_ + check_rows_end() + p * nh;
    for (int q = 0; q < nh; ++q)
      w += lambda[row + q] * path_[static_cast<std::size_t>(p)].grad.row(q).template head<nx>().transpose();
    return w;
  }

  /// hessian_ += Σ_p Σ_q λ_q Mᵀ ∇²h_q M, the path rows' own curvature.
  void add_path_curvature(const double* lambda) {
    for (std::size_t p = 0; p < path_.size(); ++p) {
      Eigen::Matrix<double, L, L> H = Eigen::Matrix<double, L, L>::Zero();
      const int row = first_row_ + check_rows_end() + static_cast<int>(p) * nh;
      for (int q = 0; q < nh; ++q)
        H.noalias() += lambda[row + q] * path_[p].hess[static_cast<std::size_t>(q)];
      if (H.isZero(0.0)) continue;
      const auto M = path_map(static_cast<int>(p));
      hessian_.noalias() += M.transpose() * H * M;
    }
  }

  /// h at every path point from the states just integrated; false if not finite.
  bool evaluate_path_points(const Plant& plant, bool derivatives) {
    bool ok = true;
    for (std::size_t p = 0; p < path_.size(); ++p)
      ok =
          evaluate_path(plant, path_state(static_cast<int>(p)), control_->value, derivatives, path_[p]) && ok;
    return ok;
  }

  const Vertex<nx>* from_;
  const Vertex<nu>* control_;
  const Vertex<1>* length_;
  const Vertex<nx>* to_;
  int first_row_;
  const std::vector<int>* checked_;  ///< state components with a finite bound (owned by the NLP)
  bool fixed_start_ = true;          ///< no component of the start node is a decision variable
  Eval eval_;
  IntervalAdjoint<Plant> adjoint_;
  bool hessian_by_adjoint_ = false;            ///< the last evaluation left a tape, not eval_.hess
  std::vector<StateOf<Plant>> check_weights_;  ///< per check point, multipliers by component (scratch)
  typename Eval::Hessian hessian_ = Eval::Hessian::Zero();  ///< of the last compute_hessian()
  std::vector<std::array<int, nz>> jac_z_;                  ///< per row, slot per z column (-1: fixed)
  std::array<int, nx> jac_next_{};                          ///< slot of ∂g_i/∂s_{k+1,i} (-1: fixed)
  std::array<std::array<int, nz>, nz> hess_{};              ///< lower-triangle slots over z (-1: fixed)
  std::vector<PathPoint<Plant>> path_;  ///< h and its derivatives per path point (none if nh = 0)
};

}  // namespace mintime
