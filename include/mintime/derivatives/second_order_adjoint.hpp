#pragma once
// mintime/derivatives/second_order_adjoint.hpp — the interval's Lagrangian Hessian by a
// forward tangent pass and a weighted backward sweep (second-order adjoint).
//
//   mintime::IntervalAdjoint<Rocket> adjoint;
//   IntervalEvaluation<Rocket> eval(/*interior_checks=*/0);
//   adjoint.forward(rocket, mintime::Integrator::RK4, 50, z, eval);  // eval.end.x, eval.end.jac
//   Eigen::Vector3d w = lambda_of_the_continuity_rows;
//   IntervalEvaluation<Rocket>::Hessian H;
//   if (adjoint.hessian(w, /*check_weights=*/nullptr, H)) ...      // H = ∇²(wᵀ Φ(z))
//
// Why: the NLP needs only the weighted sum Σ_i w_i ∇²Φ_i, never the nx Hessians apart. The
// forward pass carries first-order tangents W = ∂x/∂z through the stages (nx·nz numbers per
// state instead of a Jet2's nx·(1 + nz + nz(nz+1)/2)) and records, per stage, the plant's
// own derivatives in its local inputs (x, u): Jacobian and Hessians from a Jet2 over nx + nu
// variables, seeded afresh at every stage. The backward sweep runs the adjoints of the
// weights through the stages and sums the only curved pieces of the computation:
//   H = Σ_stages  Ŵᵀ (Σ_c F̄_c ∇²f_c) Ŵ  +  (∂h ⊗ ḟᵀK̄ + transpose),
// where Ŵ = ∂(x_stage, u)/∂z, F̄ and K̄ are the adjoints of the stage's f and of k = h·f, and
// h = ΔT/N is the only other non-linear factor. The stage sums of Runge–Kutta are linear.
// Same numbers as nested AutoDiff up to rounding (tests compare them to 1e-12). The work per
// operation grows with nz instead of a jet's nz², so the gap widens with the plant's size.
// At nz = 4 a jet is still as fast inside a solve, so IntervalEdge uses the adjoint from
// nz = 5 on (benchmarks/derivatives times both per interval; docs/derivatives.md).
//
// Memory: a tape of substeps × stages records (rocket, RK4 x 50: 200 records of 72 numbers,
// 115 kB per interval), sized at the first evaluation and reused after (it grows, and so
// allocates, only if a later problem has more sub-steps or stages).

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "../integrators/integrator.hpp"
#include "../support/inlining.hpp"
#include "interval_derivatives.hpp"
#include "jet2.hpp"

namespace mintime {

template <class Plant>
class IntervalAdjoint {
 public:
  static constexpr int nx = Plant::nx;
  static constexpr int nu = Plant::nu;
  static constexpr int nz = nx + nu + 1;
  static constexpr int L = nx + nu;  ///< the plant's local inputs (x, u)
  static constexpr int PL = L * (L + 1) / 2;
  using Eval = IntervalEvaluation<Plant>;
  using Z = typename Eval::Z;
  using State = typename Eval::State;
  using Tangent = Eigen::Matrix<double, nx, nz>;
  using Hessian = typename Eval::Hessian;

  /// Values and Jacobians of the end and check points into `eval`, and the tape for
  /// hessian(). False on NaN/Inf in a value or first derivative (hessian() tests the plant's
  /// second derivatives).
  bool forward(const Plant& plant, Integrator method, int substeps, const Z& z, Eval& eval) {
    method_ = method;
    return with_tableau(method, [&](auto t) { return forward_with<decltype(t)>(plant, substeps, z, eval); });
  }

  /// H = ∇²(w_endᵀ x_end(z) + Σ_p w_checks[p]ᵀ x_p(z)) at the point of the last forward().
  /// `check_weights` has one nx-vector per interior check point, or is null (all zero).
  /// False if H has NaN/Inf (the plant's second derivatives do at some stage).
  bool hessian(const State& w_end, const State* check_weights, Hessian& H) const {
    return with_tableau(method_, [&](auto t) { return backward_with<decltype(t)>(w_end, check_weights, H); });
  }

 private:
  struct Stage {
    Tangent x_tangent;                   ///< ∂(stage input)/∂z
    Eigen::Matrix<double, nx, L> jac;    ///< ∂f/∂(x, u) at the stage
    Eigen::Matrix<double, PL, nx> hess;  ///< ∇²f_c in (x, u), packed, one column per output
    Tangent f_tangent;                   ///< ∂f/∂z = jac · Ŵ
  };

  template <class Method>
  MINTIME_FLATTEN bool forward_with(const Plant& plant, int substeps, const Z& z, Eval& eval) {
    constexpr int S = Method::stages;
    using LJ = Jet2<L>;
    substeps_ = substeps;
    checks_ = eval.interior_checks();
    tape_.resize(static_cast<std::size_t>(S * substeps));  // allocates at the first evaluation only
    h_ = z(nz - 1) / double(substeps);
    inv_n_ = 1.0 / double(substeps);
    const int steps_per_segment = substeps / (checks_ + 1);

    State x = z.template head<nx>();
    Tangent w = Tangent::Zero();
    w.template leftCols<nx>().setIdentity();
    Eigen::Matrix<LJ, nx, 1> x_jet, f_jet;
    Eigen::Matrix<LJ, nu, 1> u_jet;
    for (int c = 0; c < nu; ++c) u_jet(c) = LJ::variable(z(nx + c), nx + c);
    State k[S];
    Tangent k_tangent[S];
    bool ok = true;
    for (int step = 0; step < substeps; ++step) {
      for (int i = 0; i < S; ++i) {
        Stage& st = tape_[static_cast<std::size_t>(step * S + i)];
        State xi = x;
        st.x_tangent = w;
        for (int j = 0; j < i; ++j)
          if (Method::a[i][j] != 0.0) {
            xi += Method::a[i][j] * k[j];
            st.x_tangent += Method::a[i][j] * k_tangent[j];
          }
        for (int c = 0; c < nx; ++c) x_jet(c) = LJ::variable(xi(c), c);
        plant(x_jet, u_jet, f_jet);
        State f;
        for (int c = 0; c < nx; ++c) {
          f(c) = f_jet(c).v;
          st.jac.row(c) = f_jet(c).g.transpose();
          st.hess.col(c) = f_jet(c).hp;
        }
        st.f_tangent.noalias() = st.jac.template leftCols<nx>() * st.x_tangent;
        st.f_tangent.template middleCols<nu>(nx) += st.jac.template rightCols<nu>();
        k[i] = h_ * f;
        k_tangent[i] = h_ * st.f_tangent;
        k_tangent[i].col(nz - 1) += inv_n_ * f;
      }
      for (int i = 0; i < S; ++i)
        if (Method::b[i] != 0.0) {
          x += Method::b[i] * k[i];
          w += Method::b[i] * k_tangent[i];
        }
      const int done = step + 1;
      if (done % steps_per_segment == 0 && done < substeps) {
        auto& point = eval.checks[static_cast<std::size_t>(done / steps_per_segment - 1)];
        point.x = x;
        point.jac = w;
        ok = ok && x.allFinite() && w.allFinite();
      }
    }
    eval.end.x = x;
    eval.end.jac = w;
    // NaN or Inf in f or its Jacobian reaches x or w (through h·f and jac·X); the plant's
    // Hessians are used only by hessian(), which tests its result.
    return ok && x.allFinite() && w.allFinite();
  }

  template <class Method>
  bool backward_with(const State& w_end, const State* check_weights, Hessian& H) const {
    constexpr int S = Method::stages;
    const int steps_per_segment = substeps_ / (checks_ + 1);
    H.setZero();
    State x_bar = w_end;
    State stage_bar[S];
    Eigen::Matrix<double, nz, 1> cross = Eigen::Matrix<double, nz, 1>::Zero();
    Eigen::Matrix<double, L, L> m;
    for (int step = substeps_ - 1; step >= 0; --step) {
      const int done = step + 1;  // x_bar is the adjoint of the state after this step
      if (check_weights != nullptr && done % steps_per_segment == 0 && done < substeps_)
        x_bar += check_weights[done / steps_per_segment - 1];
      State next_bar = x_bar;
      for (int i = S - 1; i >= 0; --i) {
        const Stage& st = tape_[static_cast<std::size_t>(step * S + i)];
        State k_bar = Method::b[i] * x_bar;
        for (int later = i + 1; later < S; ++later)
          if (Method::a[later][i] != 0.0) k_bar += Method::a[later][i] * stage_bar[later];
        const State f_bar = h_ * k_bar;
        stage_bar[i].noalias() = st.jac.template leftCols<nx>().transpose() * f_bar;
        next_bar += stage_bar[i];
        const Eigen::Matrix<double, PL, 1> packed = st.hess * f_bar;
        for (int p = 0, r = 0; r < L; ++r)
          for (int q = r; q < L; ++q, ++p) m(r, q) = m(q, r) = packed(p);
        // Ŵ = [X; E] with X = ∂x_stage/∂z and E the constant selector of the u columns, so
        // Ŵᵀ M Ŵ = Xᵀ M_xx X + (v Eᵀ + E vᵀ) + Eᵀ M_uu E with v = Xᵀ M_xu: the products with E
        // are additions to the u rows and columns. Only the lower triangle is accumulated.
        Tangent y;
        y.noalias() = m.template topLeftCorner<nx, nx>() * st.x_tangent;
        for (int col = 0; col < nz; ++col)
          for (int row = col; row < nz; ++row) {
            double sum = 0.0;
            for (int p = 0; p < nx; ++p) sum += st.x_tangent(p, col) * y(p, row);
            H(row, col) += sum;
          }
        for (int c = 0; c < nu; ++c) {
          const int uc = nx + c;
          Eigen::Matrix<double, nz, 1> v;
          v.noalias() = st.x_tangent.transpose() * m.template block<nx, 1>(0, uc);
          for (int row = 0; row < nz; ++row) {
            if (row >= uc) H(row, uc) += v(row);
            if (row <= uc) H(uc, row) += v(row);
          }
          for (int c2 = 0; c2 <= c; ++c2) H(uc, nx + c2) += m(uc, nx + c2);
        }
        cross.noalias() += st.f_tangent.transpose() * k_bar;
      }
      x_bar = next_bar;
    }
    // The ΔT row and column: h = ΔT/N multiplies every f, so ∂²/∂ΔT∂z collects cross/N.
    for (int col = 0; col < nz; ++col) H(nz - 1, col) += inv_n_ * cross(col);
    H(nz - 1, nz - 1) += inv_n_ * cross(nz - 1);
    H.template triangularView<Eigen::StrictlyUpper>() = H.transpose();
    return H.allFinite();
  }

  std::vector<Stage> tape_;
  Integrator method_ = Integrator::RK4;
  int substeps_ = 0, checks_ = 0;
  double h_ = 0.0, inv_n_ = 0.0;
};

}  // namespace mintime
