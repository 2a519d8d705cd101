// zoo_optima.cpp -- independent reference optima for the mintime benchmark zoo.
// Standard library only. Indirect methods (PMP costate shooting, switching-time
// shooting / KKT of the switching-time NLP, closed forms) + RK4 re-simulation.
//
// Build: g++ -O2 -std=c++17 -o zoo_optima zoo_optima.cpp
// Run:   ./zoo_optima          (text table, '#' lines are diagnostics)
//        ./zoo_optima --json   (JSON array)
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

using std::string;
using std::vector;
static const double PI = 3.141592653589793238462643383279502884;

// ============================================================ output
struct Rec {
  string name;
  double T;
  vector<double> us, sw;
  double err;
  vector<string> notes;
};
static vector<Rec> g_recs;
static vector<string> g_notes;
static bool g_json = false;

static void note(const char* fmt, ...) {
  char buf[2048];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  g_notes.push_back(buf);
  if (!g_json) {
    printf("#   %s\n", buf);
    fflush(stdout);
  }
}
static vector<double> cumsw(const vector<double>& taus) {  // interior switch times
  vector<double> s;
  double t = 0;
  for (size_t j = 0; j + 1 < taus.size(); ++j) {
    t += taus[j];
    s.push_back(t);
  }
  return s;
}
static double vsum(const vector<double>& v) {
  double s = 0;
  for (double a : v) s += a;
  return s;
}
static void emit(const string& name, double T, const vector<double>& us, const vector<double>& sw,
                 double err) {
  g_recs.push_back(Rec{name, T, us, sw, err, g_notes});
  g_notes.clear();
  if (!g_json) {
    printf("%-26s %.15g %d", name.c_str(), T, (int)us.size());
    for (double s : sw) printf(" %.13g", s);
    printf(" %.2e\n", err);
    printf("#   controls:");
    for (double u : us) printf(" %.12g", u);
    printf("\n\n");
    fflush(stdout);
  }
}

// ============================================================ small linear algebra
static bool lin_solve(vector<vector<double>> A, vector<double> b, vector<double>& x) {
  int n = (int)b.size();
  for (int c = 0; c < n; ++c) {
    int piv = c;
    for (int r = c + 1; r < n; ++r)
      if (fabs(A[r][c]) > fabs(A[piv][c])) piv = r;
    if (!(fabs(A[piv][c]) > 1e-300)) return false;
    std::swap(A[c], A[piv]);
    std::swap(b[c], b[piv]);
    for (int r = c + 1; r < n; ++r) {
      double f = A[r][c] / A[c][c];
      if (f == 0) continue;
      for (int k = c; k < n; ++k) A[r][k] -= f * A[c][k];
      b[r] -= f * b[c];
    }
  }
  x.assign(n, 0);
  for (int r = n - 1; r >= 0; --r) {
    double s = b[r];
    for (int k = r + 1; k < n; ++k) s -= A[r][k] * x[k];
    x[r] = s / A[r][r];
    if (!std::isfinite(x[r])) return false;
  }
  return true;
}
static double ninf(const vector<double>& r) {
  double m = 0;
  for (double a : r) m = std::max(m, fabs(a));
  return std::isfinite(m) ? m : INFINITY;
}

typedef std::function<bool(const vector<double>&, vector<double>&)> ResFn;
struct NOut {
  vector<double> v;
  double res;
  bool ok;
  int it;
};
// damped Newton, forward-difference Jacobian (square systems)
static NOut newton(const ResFn& F, vector<double> v, int maxit, double tol, double fdrel = 1e-7,
                   int maxls = 10) {
  NOut o;
  o.ok = false;
  o.it = 0;
  vector<double> r;
  if (!F(v, r)) {
    o.v = v;
    o.res = INFINITY;
    return o;
  }
  double nr = ninf(r);
  int n = (int)v.size(), m = (int)r.size();
  for (int it = 0; it < maxit && nr >= tol; ++it) {
    o.it = it + 1;
    vector<vector<double>> J(m, vector<double>(n));
    bool bad = false;
    for (int j = 0; j < n && !bad; ++j) {
      double h = fdrel * std::max(1.0, fabs(v[j]));
      vector<double> vp = v, rp;
      vp[j] += h;
      if (!F(vp, rp)) {
        vp[j] = v[j] - h;
        h = -h;
        if (!F(vp, rp)) {
          bad = true;
          break;
        }
      }
      for (int i = 0; i < m; ++i) J[i][j] = (rp[i] - r[i]) / h;
    }
    if (bad) break;
    vector<double> dx, mr(m);
    for (int i = 0; i < m; ++i) mr[i] = -r[i];
    if (!lin_solve(J, mr, dx)) break;
    double a = 1;
    bool acc = false;
    for (int ls = 0; ls < maxls; ++ls) {
      vector<double> vn(n), rn;
      for (int j = 0; j < n; ++j) vn[j] = v[j] + a * dx[j];
      if (F(vn, rn) && ninf(rn) < nr) {
        v = vn;
        r = rn;
        nr = ninf(rn);
        acc = true;
        break;
      }
      a *= 0.5;
    }
    if (!acc) break;
  }
  o.v = v;
  o.res = nr;
  o.ok = nr < tol;
  return o;
}

// ============================================================ systems (scalar, control-affine)
// f(x,u); adj(x,p,u) = -dH/dx with H = 1 + p.f; sig(x,p) = dH/du  -> u* = -umax*sign(sig)
struct HarmOsc {
  static constexpr int n = 2;
  double umax = 1;
  void f(const double* x, double u, double* d) const {
    d[0] = x[1];
    d[1] = -x[0] + u;
  }
  void adj(const double*, const double* p, double, double* dp) const {
    dp[0] = p[1];
    dp[1] = -p[0];
  }
  double sig(const double*, const double* p) const { return p[1]; }
};
struct Pend {
  static constexpr int n = 2;
  double umax = 0.5;
  void f(const double* x, double u, double* d) const {
    d[0] = x[1];
    d[1] = -sin(x[0]) + u;
  }
  void adj(const double* x, const double* p, double, double* dp) const {
    dp[0] = p[1] * cos(x[0]);
    dp[1] = -p[0];
  }
  double sig(const double*, const double* p) const { return p[1]; }
};
struct Lag {
  static constexpr int n = 3;
  double umax = 1, tau = 0.02;
  void f(const double* x, double u, double* d) const {
    d[0] = x[1];
    d[1] = x[2];
    d[2] = (u - x[2]) / tau;
  }
  void adj(const double*, const double* p, double, double* dp) const {
    dp[0] = 0;
    dp[1] = -p[0];
    dp[2] = -p[1] + p[2] / tau;
  }
  double sig(const double*, const double* p) const { return p[2] / tau; }
};
struct TwoMass {
  static constexpr int n = 4;
  double umax = 1;
  void f(const double* x, double u, double* d) const {
    d[0] = x[2];
    d[1] = x[3];
    d[2] = -(x[0] - x[1]) + u;
    d[3] = x[0] - x[1];
  }
  void adj(const double*, const double* p, double, double* dp) const {
    dp[0] = p[2] - p[3];
    dp[1] = p[3] - p[2];
    dp[2] = -p[0];
    dp[3] = -p[1];
  }
  double sig(const double*, const double* p) const { return p[2]; }
};
struct DI {
  static constexpr int n = 2;
  double umax = 1;
  void f(const double* x, double u, double* d) const {
    d[0] = x[1];
    d[1] = u;
  }
  void adj(const double*, const double* p, double, double* dp) const {
    dp[0] = 0;
    dp[1] = -p[0];
  }
  double sig(const double*, const double* p) const { return p[1]; }
};
struct TI {
  static constexpr int n = 3;
  double umax = 1;
  void f(const double* x, double u, double* d) const {
    d[0] = x[1];
    d[1] = x[2];
    d[2] = u;
  }
  void adj(const double*, const double* p, double, double* dp) const {
    dp[0] = 0;
    dp[1] = -p[0];
    dp[2] = -p[1];
  }
  double sig(const double*, const double* p) const { return p[2]; }
};
struct Servo {
  static constexpr int n = 2;
  double umax = 1;
  double k = 9.5e-2, J = 3.39e-2, Fc = 9.39e-2, al = 5.37, d = 1.93e-2;
  double acc(double v, double u) const { return (4 * k * u - (Fc * tanh(al * v) + d * v)) / J; }
  void f(const double* x, double u, double* dx) const {
    dx[0] = x[1];
    dx[1] = acc(x[1], u);
  }
};
struct Car {
  static constexpr int n = 3;
  double umax = 1;
  void f(const double* x, double u, double* d) const {
    d[0] = cos(x[2]);
    d[1] = sin(x[2]);
    d[2] = u;
  }
};

// ============================================================ integrators
template <class S>
static inline void rk4s(const S& s, double* x, double u, double h) {
  constexpr int n = S::n;
  double k1[n], k2[n], k3[n], k4[n], t[n];
  s.f(x, u, k1);
  for (int i = 0; i < n; ++i) t[i] = x[i] + 0.5 * h * k1[i];
  s.f(t, u, k2);
  for (int i = 0; i < n; ++i) t[i] = x[i] + 0.5 * h * k2[i];
  s.f(t, u, k3);
  for (int i = 0; i < n; ++i) t[i] = x[i] + h * k3[i];
  s.f(t, u, k4);
  for (int i = 0; i < n; ++i) x[i] += h * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]) / 6;
}
template <class S>
static inline void aug_rhs(const S& s, const double* z, double u, double* dz) {
  s.f(z, u, dz);
  s.adj(z, z + S::n, u, dz + S::n);
}
template <class S>
static inline void rk4a(const S& s, double* z, double u, double h) {
  constexpr int m = 2 * S::n;
  double k1[m], k2[m], k3[m], k4[m], t[m];
  aug_rhs(s, z, u, k1);
  for (int i = 0; i < m; ++i) t[i] = z[i] + 0.5 * h * k1[i];
  aug_rhs(s, t, u, k2);
  for (int i = 0; i < m; ++i) t[i] = z[i] + 0.5 * h * k2[i];
  aug_rhs(s, t, u, k3);
  for (int i = 0; i < m; ++i) t[i] = z[i] + h * k3[i];
  aug_rhs(s, t, u, k4);
  for (int i = 0; i < m; ++i) z[i] += h * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]) / 6;
}
static vector<int> make_Ns(const vector<double>& taus, int Ntot, int minN) {
  double T = 0;
  for (double t : taus) T += fabs(t);
  vector<int> N;
  for (double t : taus) N.push_back(std::max(minN, (int)ceil(fabs(t) / T * Ntot)));
  return N;
}
// piecewise-constant control, RK4 with fixed number of steps per arc (smooth in the durations)
template <class S>
static void sim_arcs(const S& s, const double* x0, const vector<double>& us, const vector<double>& taus,
                     const vector<int>& Ns, double* xT) {
  for (int i = 0; i < S::n; ++i) xT[i] = x0[i];
  for (size_t j = 0; j < us.size(); ++j) {
    double h = taus[j] / Ns[j];
    for (int k = 0; k < Ns[j]; ++k) rk4s(s, xT, us[j], h);
  }
}
template <class S>
static double resim_err(const S& s, const vector<double>& x0, const vector<double>& xf,
                        const vector<double>& us, const vector<double>& taus, int Ntot = 400000,
                        int wrap_idx = -1) {
  vector<int> Ns = make_Ns(taus, Ntot, 2000);
  double xT[8];
  sim_arcs(s, x0.data(), us, taus, Ns, xT);
  double e = 0;
  for (int i = 0; i < S::n; ++i) {
    double d = xT[i] - xf[i];
    if (i == wrap_idx) d = atan2(sin(d), cos(d));
    e = std::max(e, fabs(d));
  }
  return e;
}

// costate shooting: integrate (x,p) with u = -umax sign(sig), switches located by bisection inside the step
struct CSOut {
  double z[8];
  vector<double> sw;
  double u0, uT;
};
struct NoCB {
  void operator()(double, const double*) const {}
};
template <class S, class CB = NoCB>
static CSOut cs_int(const S& s, const double* x0, const double* p0, double T, int N, CB cb = CB()) {
  constexpr int n = S::n, m = 2 * n;
  CSOut o;
  double z[8];
  for (int i = 0; i < n; ++i) {
    z[i] = x0[i];
    z[n + i] = p0[i];
  }
  double h = T / N;
  double sg = s.sig(z, z + n), u;
  if (sg > 0) u = -s.umax;
  else if (sg < 0) u = s.umax;
  else {  // sig(0)=0: look ahead
    double zt[8];
    memcpy(zt, z, sizeof zt);
    rk4a(s, zt, s.umax, h * 1e-2);
    u = s.sig(zt, zt + n) > 0 ? -s.umax : s.umax;
  }
  o.u0 = u;
  for (int i = 0; i < N; ++i) {
    double done = 0;
    for (int guard = 0; guard < 16; ++guard) {
      double rem = h - done, z1[8];
      memcpy(z1, z, sizeof z1);
      rk4a(s, z1, u, rem);
      if (s.sig(z1, z1 + n) * u > 0) {  // argmin flips inside [0,rem]
        double a = 0, b = rem;
        for (int it = 0; it < 200; ++it) {
          double mid = 0.5 * (a + b);
          if (mid <= a || mid >= b) break;
          double zm[8];
          memcpy(zm, z, sizeof zm);
          rk4a(s, zm, u, mid);
          if (s.sig(zm, zm + n) * u > 0) b = mid;
          else a = mid;
        }
        rk4a(s, z, u, b);
        done += b;
        o.sw.push_back(i * h + done);
        u = -u;
        if (done >= h) break;
      } else {
        memcpy(z, z1, sizeof(double) * m);
        break;
      }
    }
    cb((i + 1) * h, z);
  }
  o.uT = u;
  memcpy(o.z, z, sizeof o.z);
  return o;
}
static vector<double> arcs_from_cs(const CSOut& o, double T, double umax, vector<double>& us) {
  vector<double> taus;
  us.clear();
  double t = 0, u = o.u0;
  for (double s : o.sw) {
    taus.push_back(s - t);
    us.push_back(u);
    u = -u;
    t = s;
  }
  taus.push_back(T - t);
  us.push_back(u);
  (void)umax;
  return taus;
}

// ============================================================ KKT of the switching-time NLP (state
// simulation only) min sum(tau) s.t. x(T; tau) = xf.  F = [1 + G^T lam ; g],  G = dx(T)/dtau by 5-point
// differences.
template <class S>
struct KKTOut {
  vector<double> taus, lam;
  double res;
  bool ok;
};
template <class S>
static KKTOut<S> kkt_switch(const S& s, const vector<double>& x0, const vector<double>& xf,
                            const vector<double>& us, const vector<double>& taus0, int Ntot) {
  const int n = S::n, m = (int)us.size();
  vector<int> Ns = make_Ns(taus0, Ntot, 200);
  auto g = [&](const vector<double>& taus, double* out) {
    double xT[8];
    sim_arcs(s, x0.data(), us, taus, Ns, xT);
    for (int i = 0; i < n; ++i) out[i] = xT[i] - xf[i];
  };
  auto Gfun = [&](const vector<double>& taus, vector<vector<double>>& G, double* g0) {
    g(taus, g0);
    G.assign(n, vector<double>(m));
    const double d = 1e-4;
    for (int j = 0; j < m; ++j) {
      double a[8], b[8], c[8], e[8];
      vector<double> t = taus;
      t[j] = taus[j] + 2 * d;
      g(t, a);
      t[j] = taus[j] + d;
      g(t, b);
      t[j] = taus[j] - d;
      g(t, c);
      t[j] = taus[j] - 2 * d;
      g(t, e);
      for (int i = 0; i < n; ++i) G[i][j] = (-a[i] + 8 * b[i] - 8 * c[i] + e[i]) / (12 * d);
    }
  };
  auto Ffun = [&](const vector<double>& w, vector<double>& r, vector<vector<double>>* Gout) {
    vector<double> taus(w.begin(), w.begin() + m);
    vector<vector<double>> G;
    double g0[8];
    Gfun(taus, G, g0);
    r.assign(m + n, 0);
    for (int j = 0; j < m; ++j) {
      r[j] = 1;
      for (int i = 0; i < n; ++i) r[j] += w[m + i] * G[i][j];
    }
    for (int i = 0; i < n; ++i) r[m + i] = g0[i];
    if (Gout) *Gout = G;
  };
  // initial lambda: least squares of G^T lam = -1
  vector<double> w(taus0);
  {
    vector<vector<double>> G;
    double g0[8];
    Gfun(taus0, G, g0);
    vector<vector<double>> M(n, vector<double>(n, 0));
    vector<double> rhs(n, 0), lam;
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b)
        for (int j = 0; j < m; ++j) M[a][b] += G[a][j] * G[b][j];
      M[a][a] += 1e-14;
      for (int j = 0; j < m; ++j) rhs[a] -= G[a][j];
    }
    lin_solve(M, rhs, lam);
    for (double l : lam) w.push_back(l);
  }
  KKTOut<S> o;
  o.ok = false;
  vector<double> r;
  vector<vector<double>> G;
  Ffun(w, r, &G);
  double nr = ninf(r);
  for (int it = 0; it < 25 && nr > 1e-11; ++it) {
    int N = m + n;
    vector<vector<double>> Jm(N, vector<double>(N, 0));
    for (int j = 0; j < m; ++j) {
      vector<double> wp = w, rp;
      double h = 1e-6;
      wp[j] += h;
      Ffun(wp, rp, nullptr);
      for (int i = 0; i < N; ++i) Jm[i][j] = (rp[i] - r[i]) / h;
    }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) Jm[j][m + i] = G[i][j];
    vector<double> mr(N), dx;
    for (int i = 0; i < N; ++i) mr[i] = -r[i];
    if (!lin_solve(Jm, mr, dx)) break;
    double a = 1;
    bool acc = false;
    for (int ls = 0; ls < 8; ++ls) {
      vector<double> wn(N), rn;
      vector<vector<double>> Gn;
      for (int i = 0; i < N; ++i) wn[i] = w[i] + a * dx[i];
      Ffun(wn, rn, &Gn);
      if (ninf(rn) < nr) {
        w = wn;
        r = rn;
        G = Gn;
        nr = ninf(rn);
        acc = true;
        break;
      }
      a *= 0.5;
    }
    if (!acc) break;
  }
  o.taus.assign(w.begin(), w.begin() + m);
  o.lam.assign(w.begin() + m, w.end());
  o.res = nr;
  o.ok = nr < 1e-9;
  return o;
}

// ============================================================ linear moment problems (exact)
// Reachable moments M(T)=int_0^T u(t) phi(t) dt, u = u0*(-1)^j on arc j.  Unknowns: k switch times, T, lam.
// Equations: M = M*, lam.phi(s_i)=0, 1 + u_last lam.phi(T) = 0.   Certificate: u_j * lam.phi(t) < 0 on every
// arc
// => lam.M* = -int_0^T |lam.phi| and no T'<T can reach M* (support function argument) => global optimum.
struct MomOut {
  bool ok, sign_ok;
  vector<double> sw, lam;
  double T, res, margin;
};
typedef std::function<void(double, double*)> BasisFn;
static MomOut moment_kkt(int m, BasisFn phi, BasisFn Phi, vector<double> Mstar, double u0, vector<double> sw0,
                         double T0) {
  int k = (int)sw0.size();
  auto unpack = [&](const vector<double>& v, vector<double>& s) {
    s.assign(k + 2, 0);
    for (int i = 0; i < k; ++i) s[i + 1] = v[i];
    s[k + 1] = v[k];
  };
  double ulast = (k % 2 == 0) ? u0 : -u0;
  ResFn F = [&](const vector<double>& v, vector<double>& r) -> bool {
    vector<double> s;
    unpack(v, s);
    r.assign(m + k + 1, 0);
    double A[8], B[8], u = u0;
    for (int j = 0; j <= k; ++j) {
      Phi(s[j], A);
      Phi(s[j + 1], B);
      for (int i = 0; i < m; ++i) r[i] += u * (B[i] - A[i]);
      u = -u;
    }
    for (int i = 0; i < m; ++i) r[i] -= Mstar[i];
    const double* lam = &v[k + 1];
    for (int i = 0; i < k; ++i) {
      phi(s[i + 1], A);
      double sg = 0;
      for (int l = 0; l < m; ++l) sg += lam[l] * A[l];
      r[m + i] = sg;
    }
    phi(v[k], A);
    double sg = 0;
    for (int l = 0; l < m; ++l) sg += lam[l] * A[l];
    r[m + k] = 1 + ulast * sg;
    return true;
  };
  // initial lam by least squares
  vector<double> v(sw0);
  v.push_back(T0);
  {
    vector<vector<double>> rows;
    vector<double> rhs;
    double A[8];
    for (int i = 0; i < k; ++i) {
      phi(sw0[i], A);
      rows.push_back(vector<double>(A, A + m));
      rhs.push_back(0);
    }
    phi(T0, A);
    vector<double> rw(A, A + m);
    for (double& x : rw) x *= ulast;
    rows.push_back(rw);
    rhs.push_back(-1);
    vector<vector<double>> M(m, vector<double>(m, 0));
    vector<double> b(m, 0), lam;
    for (size_t q = 0; q < rows.size(); ++q)
      for (int a = 0; a < m; ++a) {
        b[a] += rows[q][a] * rhs[q];
        for (int c = 0; c < m; ++c) M[a][c] += rows[q][a] * rows[q][c];
      }
    for (int a = 0; a < m; ++a) M[a][a] += 1e-12;
    lin_solve(M, b, lam);
    for (double l : lam) v.push_back(l);
  }
  NOut no = newton(F, v, 60, 1e-13);
  MomOut o;
  o.ok = no.ok;
  o.res = no.res;
  vector<double> s;
  unpack(no.v, s);
  o.sw.assign(s.begin() + 1, s.end() - 1);
  o.T = s[k + 1];
  o.lam.assign(no.v.begin() + k + 1, no.v.end());
  // sign certificate
  double mx = 0, mn = INFINITY;
  double A[8];
  for (int j = 0; j <= k; ++j) {
    double u = (j % 2 == 0) ? u0 : -u0;
    for (int q = 1; q < 400; ++q) {
      double t = s[j] + (s[j + 1] - s[j]) * q / 400.0;
      phi(t, A);
      double sg = 0;
      for (int l = 0; l < m; ++l) sg += o.lam[l] * A[l];
      mx = std::max(mx, fabs(sg));
      mn = std::min(mn, -u * sg);
    }
  }
  o.margin = mn / mx;
  o.sign_ok = mn > 0;
  bool mono = true;
  for (int j = 0; j <= k; ++j)
    if (!(s[j + 1] > s[j])) mono = false;
  o.sign_ok = o.sign_ok && mono;
  return o;
}

// ============================================================ generic costate multi-start (full unknowns
// p(0),T + H(0)=0)
template <class S>
static bool cs_multistart(const S& s, const vector<double>& x0, const vector<double>& xf, int nstart,
                          double Tlo, double Thi, double pr, unsigned seed, int Nsteps, int Nfine,
                          double& Tbest, CSOut& obest, vector<double>& vbest, int& nconv, int& ndist) {
  constexpr int n = S::n;
  ResFn F = [&](const vector<double>& v, vector<double>& r) -> bool {
    double T = v[n];
    if (!(T > 1e-3 && T < 100)) return false;
    double p0[4];
    for (int i = 0; i < n; ++i) p0[i] = v[i];
    CSOut o = cs_int(s, x0.data(), p0, T, Nsteps);
    r.resize(n + 1);
    for (int i = 0; i < n; ++i) r[i] = o.z[i] - xf[i];
    double f0[4];
    s.f(x0.data(), o.u0, f0);
    double H = 1;
    for (int i = 0; i < n; ++i) H += p0[i] * f0[i];
    r[n] = H;
    return true;
  };
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  Tbest = INFINITY;
  nconv = 0;
  vector<double> Ts;
  for (int st = 0; st < nstart; ++st) {
    vector<double> v(n + 1);
    for (int i = 0; i < n; ++i) v[i] = pr * (2 * U(rng) - 1);
    v[n] = Tlo + (Thi - Tlo) * U(rng);
    NOut no = newton(F, v, 40, 1e-9, 1e-7, 8);
    if (!no.ok) continue;
    ++nconv;
    Ts.push_back(no.v[n]);
    if (no.v[n] < Tbest) {
      Tbest = no.v[n];
      vbest = no.v;
    }
  }
  if (nconv > 0) {  // polish best with fine steps
    int Nc = Nsteps;
    Nsteps = Nfine;
    NOut no = newton(F, vbest, 20, 1e-12);
    vbest = no.v;
    Tbest = no.v[n];
    double p0[4];
    for (int i = 0; i < n; ++i) p0[i] = vbest[i];
    obest = cs_int(s, x0.data(), p0, Tbest, Nsteps);
    Nsteps = Nc;
  }
  std::sort(Ts.begin(), Ts.end());
  ndist = 0;
  for (size_t i = 0; i < Ts.size(); ++i)
    if (i == 0 || Ts[i] - Ts[i - 1] > 1e-7 * std::max(1.0, Ts[i])) ++ndist;
  return nconv > 0;
}

// ============================================================ 1. harmonic oscillator
static void harmonic() {
  if (!g_json) printf("# ---- 1. harmonic_oscillator\n");
  HarmOsc S;
  vector<double> x0 = {8, 0}, xf = {0, 0};
  double T = 4 * PI;
  vector<double> us = {1, -1, 1, -1}, taus = {PI, PI, PI, PI};
  // (a) closed form: z=x1+i x2, z(T)=0 <=> int_0^T e^{is} u ds = 8i ; max Im = int_0^T |sin s| ds = 2
  // floor(T/pi)+1-cos(T mod pi)
  note(
      "closed form: need int_0^T u(s) e^{is} ds = 8i; sup over |u|<=1 of Im(...) = int_0^T|sin s|ds < 8 for "
      "T<4pi, =8 at 4pi with u=sign(sin s) => T*=4pi, unique u");
  // (b) switching-time shooting with PMP spacing pi (sigma = p2 is a sinusoid of period 2pi): unknowns (t1,
  // T)
  {
    ResFn F = [&](const vector<double>& v, vector<double>& r) -> bool {
      vector<double> tt = {v[0], PI, PI, v[1] - v[0] - 2 * PI};
      vector<int> Ns = {20000, 20000, 20000, 20000};
      double xT[2];
      sim_arcs(S, x0.data(), us, tt, Ns, xT);
      r = {xT[0], xT[1]};
      return true;
    };
    NOut no = newton(F, {2.5, 12.0}, 50, 1e-12);
    note(
        "switching-time shooting (t1, T; spacing pi): ok=%d t1=%.15g T=%.15g |T-4pi|=%.2e (residual is "
        "quadratic in T-4pi: abnormal/degenerate)",
        no.ok, no.v[0], no.v[1], fabs(no.v[1] - 4 * PI));
  }
  // (c) costate shooting. Normal multiplier (H=0) impossible: switches at 0,pi,..,4pi force p2(0)=0 =>
  // H(0)=p0 => abnormal.
  {
    int nconv = 0;
    double Tmin = INFINITY, phimin = 0;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> U(0, 1);
    for (int st = 0; st < 200; ++st) {
      ResFn F = [&](const vector<double>& v, vector<double>& r) -> bool {
        double T = v[1];
        if (!(T > 0.1 && T < 40)) return false;
        double p0[2] = {cos(v[0]), sin(v[0])};
        CSOut o = cs_int(S, x0.data(), p0, T, 20000);
        r = {o.z[0], o.z[1]};
        return true;
      };
      NOut no = newton(F, {2 * PI * U(rng), 10 + 6 * U(rng)}, 60, 1e-10);
      if (no.ok) {
        ++nconv;
        if (no.v[1] < Tmin) {
          Tmin = no.v[1];
          phimin = no.v[0];
        }
      }
    }
    note(
        "abnormal costate shooting (p0=0, p(0)=(cos phi, sin phi)): %d/200 starts converged, min T=%.15g "
        "(|T-4pi|=%.1e), phi mod pi=%.2e",
        nconv, Tmin, fabs(Tmin - 4 * PI), fabs(remainder(phimin, PI)));
    double Tb;
    CSOut ob;
    vector<double> vb;
    int nc, nd;
    cs_multistart(S, x0, xf, 200, 8, 20, 5.0, 11, 4000, 20000, Tb, ob, vb, nc, nd);
    note(
        "normal costate shooting (H=0) from 200 starts: %d 'converged', best |p(0)|=%.1e (diverges: normal "
        "multiplier tends to the abnormal one), T=%.12g",
        nc, hypot(vb[0], vb[1]), Tb);
  }
  // (d) certificate: lam=(0,-1): sigma=-sin t, u=-sign(sigma)=sign(sin t) on every arc
  double err = resim_err(S, x0, xf, us, taus);
  emit("harmonic_oscillator", T, us, cumsw(taus), err);
}

// ============================================================ 2. stiff lag
static void lag_arc(double* x, double u, double t, double tau) {
  double E = exp(-t / tau), em = -expm1(-t / tau), c = x[2] - u;
  double x1 = x[0] + x[1] * t + u * t * t / 2 + c * tau * (t - tau * em);
  double x2 = x[1] + u * t + c * tau * em;
  double x3 = u + c * E;
  x[0] = x1;
  x[1] = x2;
  x[2] = x3;
}
static void stiff_lag() {
  if (!g_json) printf("# ---- 2. stiff_lag\n");
  Lag S;
  const double tau = S.tau;
  vector<double> x0 = {0, 0, 0}, xf = {1, 0, 0}, us = {1, -1, 1};
  ResFn Fex = [&](const vector<double>& v, vector<double>& r) -> bool {
    double x[3] = {0, 0, 0};
    for (int j = 0; j < 3; ++j) lag_arc(x, us[j], v[j], tau);
    r = {x[0] - 1, x[1], x[2]};
    return true;
  };
  NOut ex = newton(Fex, {1 + tau, 1, tau * log(2.0)}, 80, 1e-14);
  vector<double> taus = ex.v;
  double T = vsum(taus);
  note("closed-form arcs + Newton on (tau1,tau2,tau3): ok=%d res=%.1e  durations %.15g %.15g %.15g", ex.ok,
       ex.res, taus[0], taus[1], taus[2]);
  // cross-check: Newton with fine RK4 arcs (h ~ tau/4000)
  {
    vector<int> Ns = make_Ns(taus, 400000, 2000);
    ResFn F = [&](const vector<double>& v, vector<double>& r) -> bool {
      double xT[3];
      sim_arcs(S, x0.data(), us, v, Ns, xT);
      r = {xT[0] - 1, xT[1], xT[2]};
      return true;
    };
    NOut rk = newton(F, {1.0, 1.0, 0.01}, 80, 1e-12);
    note("RK4-arc switching-time Newton: ok=%d T=%.15g  |dT| vs closed form=%.2e", rk.ok, vsum(rk.v),
         fabs(vsum(rk.v) - T));
  }
  // PMP certificate: costate backward p(t)=exp(A^T(T-t)) p(T) (stable backward); p(T): sig(t1)=sig(t2)=0,
  // H(T)=0 -> p3(T)=-tau
  {
    double t1 = taus[0], t2 = taus[0] + taus[1];
    // integrate 3 unit costates backward, sample sig; dp/dt = -A^T p  -> backward step with h<0
    const int NB = 300000;
    double h = -T / NB;
    vector<vector<double>> sigs(3, vector<double>(NB + 1));
    double s1[3], s2[3];
    for (int c = 0; c < 3; ++c) {
      double p[3] = {0, 0, 0};
      p[c] = 1;
      sigs[c][NB] = p[2] / tau;
      double t = T;
      int i1 = -1, i2 = -1;
      for (int i = NB - 1; i >= 0; --i) {
        // RK4 on linear costate only
        auto rhs = [&](const double* q, double* d) {
          d[0] = 0;
          d[1] = -q[0];
          d[2] = -q[1] + q[2] / tau;
        };
        double k1[3], k2[3], k3[3], k4[3], q[3];
        rhs(p, k1);
        for (int j = 0; j < 3; ++j) q[j] = p[j] + 0.5 * h * k1[j];
        rhs(q, k2);
        for (int j = 0; j < 3; ++j) q[j] = p[j] + 0.5 * h * k2[j];
        rhs(q, k3);
        for (int j = 0; j < 3; ++j) q[j] = p[j] + h * k3[j];
        rhs(q, k4);
        for (int j = 0; j < 3; ++j) p[j] += h * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]) / 6;
        t += h;
        sigs[c][i] = p[2] / tau;
        (void)i1;
        (void)i2;
      }
      (void)t;
    }
    // sigma at t1,t2 by linear interpolation of the fine grid (grid spacing T/NB ~ 7e-6) -> use cubic via
    // exact re-integration instead
    auto sig_at = [&](int c, double tq) {
      double p[3] = {0, 0, 0};
      p[c] = 1;
      int NBq = 200000;
      double hq = -(T - tq) / NBq;
      for (int i = 0; i < NBq; ++i) {
        auto rhs = [&](const double* q, double* d) {
          d[0] = 0;
          d[1] = -q[0];
          d[2] = -q[1] + q[2] / tau;
        };
        double k1[3], k2[3], k3[3], k4[3], q[3];
        rhs(p, k1);
        for (int j = 0; j < 3; ++j) q[j] = p[j] + 0.5 * hq * k1[j];
        rhs(q, k2);
        for (int j = 0; j < 3; ++j) q[j] = p[j] + 0.5 * hq * k2[j];
        rhs(q, k3);
        for (int j = 0; j < 3; ++j) q[j] = p[j] + hq * k3[j];
        rhs(q, k4);
        for (int j = 0; j < 3; ++j) p[j] += hq * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]) / 6;
      }
      return p[2] / tau;
    };
    for (int c = 0; c < 3; ++c) {
      s1[c] = sig_at(c, t1);
      s2[c] = sig_at(c, t2);
    }
    // c2 = -tau fixed; solve s1[0]c0+s1[1]c1 = -s1[2]c2, same for s2
    double c2 = -tau;
    vector<vector<double>> M = {{s1[0], s1[1]}, {s2[0], s2[1]}};
    vector<double> b = {-s1[2] * c2, -s2[2] * c2}, c01;
    lin_solve(M, b, c01);
    double pT[3] = {c01[0], c01[1], c2};
    double mn = INFINITY, mx = 0;
    for (int i = 1; i < NB; ++i) {
      double t = T * i / NB;
      if (fabs(t - t1) < 1e-4 || fabs(t - t2) < 1e-4) continue;
      double sg = pT[0] * sigs[0][i] + pT[1] * sigs[1][i] + pT[2] * sigs[2][i];
      double u = t < t1 ? 1 : (t < t2 ? -1 : 1);
      mn = std::min(mn, -u * sg);
      mx = std::max(mx, fabs(sg));
    }
    note(
        "PMP check: p(T)=(%.10g, %.10g, %.10g) from sig(t1)=sig(t2)=0,H(T)=0; u*sig<0 on all arcs: %s (min "
        "-u*sig/max|sig| = %.2e)",
        pT[0], pT[1], pT[2], mn > 0 ? "yes" : "NO", mn / mx);
    note(
        "linear normal system, A*xf=0 => extremal reaching target is the unique time-optimal control (<= "
        "n-1=2 switches, real eigenvalues)");
    note(
        "forward costate shooting is ill-posed here: p3' = p3/tau - p2 grows like exp(t/tau)=exp(%.0f) over "
        "[0,T]",
        T / tau);
  }
  double err = resim_err(S, x0, xf, us, taus, 1000000);
  emit("stiff_lag", T, us, cumsw(taus), err);
}

// ============================================================ 3. pendulum swing-up
static void pendulum() {
  if (!g_json) printf("# ---- 3. pendulum_swing_up\n");
  Pend P;
  const double x0[2] = {0, 0};
  vector<double> vx0 = {0, 0}, vxf = {PI, 0};
  struct Sol {
    double T, p1, p2;
    int nsw;
    int hits;
  };
  vector<Sol> sols;
  const int NS = 6000;
  const double Tmax = 30;
  int ntried = 0, nconv = 0;
  for (int dir = 0; dir < 2; ++dir) {
    double p2 = dir == 0 ? -2.0 : 2.0;  // H(0)=1-0.5|p2(0)|=0 ; p2<0 -> u(0)=+0.5
    ResFn F = [&](const vector<double>& v, vector<double>& r) -> bool {
      double T = v[1];
      if (!(T > 0.05 && T < 2 * Tmax)) return false;
      double p0[2] = {v[0], p2};
      CSOut o = cs_int(P, x0, p0, T, NS);
      r = {o.z[0] - PI, o.z[1]};
      return true;
    };
    vector<vector<double>> seeds;
    const int NSCAN = 20000;
    const double Tscan = 20;
    for (int i = 0; i < NSCAN;
         ++i) {  // dense scan of the 1-parameter extremal family p1(0)=2tan(psi), t<=Tscan
      double psi = -1.5704 + 3.1408 * (i + 0.5) / NSCAN, p1 = 2 * tan(psi);
      double p0[2] = {p1, p2};
      double d1 = 1e9, d2 = 1e9, tp = 0;
      cs_int(P, x0, p0, Tscan, (int)(Tscan / 5e-3), [&](double t, const double* z) {
        double d = hypot(z[0] - PI, z[1]);
        if (d1 < d2 && d1 < d && d1 < 0.5) seeds.push_back({p1, tp});
        d2 = d1;
        d1 = d;
        tp = t;
      });
    }
    int nscan = (int)seeds.size();
    std::mt19937_64 rng(1000 + dir);
    std::uniform_real_distribution<double> U(0, 1);
    for (int i = 0; i < 1000; ++i) seeds.push_back({2 * tan((U(rng) - 0.5) * 3.1), 1 + (Tmax - 1) * U(rng)});
    int nc_dir = 0;
    for (auto& sd : seeds) {
      NOut no = newton(F, sd, 30, 1e-9, 1e-7, 8);
      ++ntried;
      if (!no.ok) continue;
      ++nconv;
      ++nc_dir;
      double p0[2] = {no.v[0], p2};
      CSOut o = cs_int(P, x0, p0, no.v[1], NS);
      sols.push_back({no.v[1], no.v[0], p2, (int)o.sw.size(), 1});
    }
    note(
        "u(0)=%+.1f: %d seeds (%d from local minima of |x(t)-target|<0.5, t<=20, on a 20000-point scan of "
        "p1(0)=2tan(psi); 1000 random (p1,T)), %d converged",
        dir == 0 ? 0.5 : -0.5, (int)seeds.size(), nscan, nc_dir);
  }
  std::sort(sols.begin(), sols.end(), [](const Sol& a, const Sol& b) { return a.T < b.T; });
  vector<Sol> dist;
  for (auto& s : sols) {
    bool found = false;
    for (auto& d : dist)
      if (fabs(d.T - s.T) < 1e-6 * std::max(1.0, s.T) && d.nsw == s.nsw && d.p2 == s.p2) {
        d.hits++;
        found = true;
        break;
      }
    if (!found) dist.push_back(s);
  }
  note("%d Newton runs, %d converged, %d distinct extremals (T, #switches, first sign). Lowest 12:", ntried,
       nconv, (int)dist.size());
  for (size_t i = 0; i < dist.size() && i < 12; ++i)
    note("  T=%.10f  arcs=%d  u(0)=%+.1f  p1(0)=%+.8f  hits=%d", dist[i].T, dist[i].nsw + 1,
         dist[i].p2 < 0 ? 0.5 : -0.5, dist[i].p1, dist[i].hits);
  note(
      "no singular arc: p2=0 on an interval => p1=-p2'=0 => H=1 != 0; at an isolated zero of p2, H=0 gives "
      "p1*x2=-1, so p2'=-p1 != 0 (simple zero, clean switch)");
  // refine best per direction
  if (dist.empty()) return;
  int gdir = dist[0].p2 < 0 ? 0 : 1;  // global optimum first
  for (int dd = 0; dd < 2; ++dd) {
    int dir = dd == 0 ? gdir : 1 - gdir;
    double p2 = dir == 0 ? -2.0 : 2.0;
    const Sol* best = nullptr;
    for (auto& d : dist)
      if (d.p2 == p2) {
        best = &d;
        break;
      }
    if (!best) continue;
    const int NF = 400000;
    ResFn F = [&](const vector<double>& v, vector<double>& r) -> bool {
      double p0[2] = {v[0], p2};
      CSOut o = cs_int(P, x0, p0, v[1], NF);
      r = {o.z[0] - PI, o.z[1]};
      return true;
    };
    NOut no = newton(F, {best->p1, best->T}, 20, 1e-13, 1e-7, 10);
    if (!no.ok && no.res > 1e-11) note("WARNING refine residual %.2e", no.res);
    double T = no.v[1];
    double p0[2] = {no.v[0], p2};
    CSOut o = cs_int(P, x0, p0, T, NF);
    double f[2];
    P.f(o.z, o.uT, f);
    double HT = 1 + o.z[2] * f[0] + o.z[3] * f[1];
    vector<double> us, taus = arcs_from_cs(o, T, 0.5, us);
    double minp2 = INFINITY;  // at switches p2=0 => H=1+p1 x2 => |p1| = 1/|x2| != 0: zeros simple
    note("costate shooting fine (N=%d): T=%.15g p1(0)=%.15g res=%.1e H(T)=%.1e, #switches=%zu", NF, T,
         no.v[0], no.res, HT, o.sw.size());
    (void)minp2;
    KKTOut<Pend> kk = kkt_switch(P, vx0, vxf, us, taus, 60000);
    double Tk = vsum(kk.taus), dsw = 0;
    for (size_t j = 0; j < taus.size(); ++j) dsw = std::max(dsw, fabs(kk.taus[j] - taus[j]));
    note(
        "switching-time NLP KKT (state-only RK4, 5-pt FD gradients): ok=%d res=%.1e T=%.15g |dT|=%.1e max|d "
        "tau|=%.1e lam=(%.8g,%.8g) vs p(T)=(%.8g,%.8g)",
        kk.ok, kk.res, Tk, fabs(Tk - T), dsw, kk.lam[0], kk.lam[1], o.z[2], o.z[3]);
    double err = resim_err(P, vx0, vxf, us, taus, 400000);
    bool global = (best == &dist[0]);
    emit(global ? "pendulum_swing_up" : (p2 < 0 ? "pendulum_swing_up_u0_plus" : "pendulum_swing_up_u0_minus"),
         T, us, cumsw(taus), err);
  }
}

// ============================================================ 5. two-mass spring
static void two_mass() {
  if (!g_json) printf("# ---- 5. two_mass_spring\n");
  TwoMass S;
  const double x0[4] = {0, 0, 0, 0};
  vector<double> vx0 = {0, 0, 0, 0}, vxf = {1, 1, 0, 0};
  struct Sol {
    double T;
    vector<double> v;
    double p2;
    int nsw;
    int hits;
  };
  vector<Sol> sols;
  const int NS = 5000;
  int nconv = 0, ntried = 0;
  for (int dir = 0; dir < 2; ++dir) {
    double p2 = dir == 0 ? -1.0 : 1.0;  // H(0)=1-|p3(0)|=0
    ResFn F = [&](const vector<double>& v, vector<double>& r) -> bool {
      double T = v[3];
      if (!(T > 0.1 && T < 30)) return false;
      double p0[4] = {v[0], v[1], p2, v[2]};
      CSOut o = cs_int(S, x0, p0, T, NS);
      r = {o.z[0] - 1, o.z[1] - 1, o.z[2], o.z[3]};
      return true;
    };
    std::mt19937_64 rng(2000 + dir);
    std::uniform_real_distribution<double> U(0, 1);
    for (int i = 0; i < 1500; ++i) {
      double sc = pow(10.0, -1 + 1.5 * U(rng));
      vector<double> v = {sc * (2 * U(rng) - 1), sc * (2 * U(rng) - 1), sc * (2 * U(rng) - 1),
                          2.5 + 9.5 * U(rng)};
      NOut no = newton(F, v, 40, 1e-10, 1e-7, 8);
      ++ntried;
      if (!no.ok) continue;
      ++nconv;
      double p0[4] = {no.v[0], no.v[1], p2, no.v[2]};
      CSOut o = cs_int(S, x0, p0, no.v[3], NS);
      sols.push_back({no.v[3], no.v, p2, (int)o.sw.size(), 1});
    }
  }
  std::sort(sols.begin(), sols.end(), [](const Sol& a, const Sol& b) { return a.T < b.T; });
  vector<Sol> dist;
  for (auto& s : sols) {
    bool f = false;
    for (auto& d : dist)
      if (fabs(d.T - s.T) < 1e-6 * s.T && d.nsw == s.nsw && d.p2 == s.p2) {
        d.hits++;
        f = true;
        break;
      }
    if (!f) dist.push_back(s);
  }
  note(
      "costate shooting: %d starts (p(0) log-uniform scale, p3(0)=+-1 from H(0)=0), %d converged, %d "
      "distinct:",
      ntried, nconv, (int)dist.size());
  for (size_t i = 0; i < dist.size() && i < 8; ++i)
    note("  T=%.10f arcs=%d u(0)=%+.0f hits=%d", dist[i].T, dist[i].nsw + 1, -dist[i].p2, dist[i].hits);
  if (dist.empty()) return;
  const Sol& b = dist[0];
  const int NF = 300000;
  ResFn F = [&](const vector<double>& v, vector<double>& r) -> bool {
    double p0[4] = {v[0], v[1], b.p2, v[2]};
    CSOut o = cs_int(S, x0, p0, v[3], NF);
    r = {o.z[0] - 1, o.z[1] - 1, o.z[2], o.z[3]};
    return true;
  };
  NOut no = newton(F, b.v, 20, 1e-13);
  double T = no.v[3];
  double p0[4] = {no.v[0], no.v[1], b.p2, no.v[2]};
  CSOut o = cs_int(S, x0, p0, T, NF);
  vector<double> us, taus = arcs_from_cs(o, T, 1, us);
  note("costate shooting fine: T=%.15g res=%.1e p(0)=(%.10g, %.10g, %.10g, %.10g)", T, no.res, p0[0], p0[1],
       p0[2], p0[3]);
  // exact moment formulation: s=x1+x2 (s''=u), q=x1-x2 (q''=-2q+u), w=sqrt2
  const double w = sqrt(2.0);
  BasisFn phi = [w](double t, double* a) {
    a[0] = 1;
    a[1] = t;
    a[2] = cos(w * t);
    a[3] = sin(w * t);
  };
  BasisFn Phi = [w](double t, double* a) {
    a[0] = t;
    a[1] = t * t / 2;
    a[2] = sin(w * t) / w;
    a[3] = -cos(w * t) / w;
  };
  MomOut mo = moment_kkt(4, phi, Phi, {0, -2, 0, 0}, us[0], cumsw(taus), T);
  double dsw = 0;
  vector<double> sw = cumsw(taus);
  for (size_t i = 0; i < sw.size(); ++i) dsw = std::max(dsw, fabs(mo.sw[i] - sw[i]));
  note(
      "exact moment KKT (int u=0, int t u=-2, int u cos wt = int u sin wt = 0): ok=%d res=%.1e T=%.15g "
      "|dT|=%.1e max|dsw|=%.1e; certificate u*sigma<0 on all arcs: %s (margin %.2e)",
      mo.ok, mo.res, mo.T, fabs(mo.T - T), dsw, mo.sign_ok ? "yes" : "NO", mo.margin);
  // time symmetry
  double asym = 0;
  for (size_t i = 0; i < sw.size(); ++i) asym = std::max(asym, fabs(sw[i] + sw[sw.size() - 1 - i] - T));
  note("time symmetry max|t_i + t_{k+1-i} - T| = %.1e ; u(T-t) = %s u(t)", asym,
       (us.size() % 2 == 1) ? "+" : "-");
  KKTOut<TwoMass> kk = kkt_switch(S, vx0, vxf, us, taus, 40000);
  note("switching-time NLP KKT (RK4): ok=%d res=%.1e T=%.15g |dT|=%.1e", kk.ok, kk.res, vsum(kk.taus),
       fabs(vsum(kk.taus) - T));
  double err = resim_err(S, vx0, vxf, us, taus, 400000);
  // report the exact-moment switch times (machine precision)
  vector<double> tex;
  double tp = 0;
  for (double s : mo.sw) {
    tex.push_back(s - tp);
    tp = s;
  }
  tex.push_back(mo.T - tp);
  double err2 = resim_err(S, vx0, vxf, us, tex, 400000);
  note("re-simulation error with costate switch times %.2e, with exact-moment switch times %.2e", err, err2);
  emit("two_mass_spring", mo.T, us, mo.sw, err2);
}

// ============================================================ 4. servo
static double simpson(const std::function<double(double)>& f, double a, double b, int n) {
  if (n % 2) ++n;
  double h = (b - a) / n, s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += f(a + i * h) * (i % 2 ? 4 : 2);
  return s * h / 3;
}
static void servo() {
  if (!g_json) printf("# ---- 4. servo_long_move / servo_short_move\n");
  Servo S;
  const double vmax = 5;
  auto dacc = [&](double v) { return S.J / (4 * S.k - S.Fc * tanh(S.al * v) - S.d * v); };  // dt/dv, u=+1
  auto dbrk = [&](double v) { return S.J / (4 * S.k + S.Fc * tanh(S.al * v) + S.d * v); };  // dt/d(-v), u=-1
  auto tacc = [&](double v, int n) { return simpson(dacc, 0, v, n); };
  auto xacc = [&](double v, int n) { return simpson([&](double w) { return w * dacc(w); }, 0, v, n); };
  auto tbrk = [&](double v, int n) { return simpson(dbrk, 0, v, n); };
  auto xbrk = [&](double v, int n) { return simpson([&](double w) { return w * dbrk(w); }, 0, v, n); };
  // long move
  int nq = 2000000;
  double ta = tacc(vmax, nq), xa = xacc(vmax, nq), tb = tbrk(vmax, nq), xb = xbrk(vmax, nq);
  double ta2 = tacc(vmax, nq / 4), xa2 = xacc(vmax, nq / 4), tb2 = tbrk(vmax, nq / 4),
         xb2 = xbrk(vmax, nq / 4);
  double uc = (S.Fc * tanh(vmax * S.al) + S.d * vmax) / (4 * S.k);
  double tc = (20 - xa - xb) / vmax, T = ta + tc + tb;
  note(
      "quadrature: t_acc=%.15g x_acc=%.15g t_brk=%.15g x_brk=%.15g (Simpson n=2e6; n=5e5 diff %.1e) "
      "u_coast=%.15g coast %.15g s",
      ta, xa, tb, xb,
      std::max(std::max(fabs(ta - ta2), fabs(xa - xa2)), std::max(fabs(tb - tb2), fabs(xb - xb2))), uc, tc);
  vector<double> x0 = {0, 0}, xf = {20, 0};
  vector<double> us = {1, uc, -1}, taus = {ta, tc, tb};
  {  // cross-check: ODE switching-time Newton, unknowns (t_acc, t_coast, t_brk), eqs x2(t_acc)=5, x(T)=xf
    vector<int> Ns = {200000, 200000, 200000};
    ResFn F = [&](const vector<double>& v, vector<double>& r) -> bool {
      double x[2] = {0, 0};
      for (int k = 0; k < Ns[0]; ++k) rk4s(S, x, 1.0, v[0] / Ns[0]);
      double e0 = x[1] - vmax;
      for (int k = 0; k < Ns[1]; ++k) rk4s(S, x, uc, v[1] / Ns[1]);
      for (int k = 0; k < Ns[2]; ++k) rk4s(S, x, -1.0, v[2] / Ns[2]);
      r = {e0, x[0] - 20, x[1]};
      return true;
    };
    NOut no = newton(F, {1, 3, 0.5}, 40, 1e-11);
    note("ODE switching-time Newton: ok=%d T=%.15g |dT|=%.1e (t_acc %.15g, t_coast %.15g, t_brk %.15g)",
         no.ok, vsum(no.v), fabs(vsum(no.v) - T), no.v[0], no.v[1], no.v[2]);
  }
  note(
      "optimality: for monotone motion T=int dx/v(x); any feasible v(x) <= min(v_acc(x), vmax, v_brk(x)) "
      "(comparison of dv/dx ODEs), attained by bang-boundary-bang");
  double err = resim_err(S, x0, xf, us, taus, 600000);
  emit("servo_long_move", T, us, cumsw(taus), err);
  // short move 0 -> 2 : accelerate to v_s, brake: x_acc(v_s)+x_brk(v_s)=2
  double lo = 0, hi = vmax;
  int ns = 400000;
  for (int it = 0; it < 100; ++it) {
    double m = 0.5 * (lo + hi);
    if (xacc(m, ns) + xbrk(m, ns) > 2) hi = m;
    else lo = m;
  }
  double vs = 0.5 * (lo + hi);
  double t1 = tacc(vs, 2000000), t2 = tbrk(vs, 2000000);
  double Ts = t1 + t2;
  note("short move: peak speed v_s=%.15g < vmax (bound inactive); t_acc=%.15g t_brk=%.15g", vs, t1, t2);
  vector<double> xf2 = {2, 0}, us2 = {1, -1}, taus2 = {t1, t2};
  {
    vector<int> Ns = {200000, 200000};
    ResFn F = [&](const vector<double>& v, vector<double>& r) -> bool {
      double xT[2];
      sim_arcs(S, x0.data(), us2, v, Ns, xT);
      r = {xT[0] - 2, xT[1]};
      return true;
    };
    NOut no = newton(F, {0.5, 0.5}, 40, 1e-12);
    note("ODE switching-time Newton (t1, T): ok=%d T=%.15g |dT|=%.1e t1=%.15g", no.ok, vsum(no.v),
         fabs(vsum(no.v) - Ts), no.v[0]);
  }
  double err2 = resim_err(S, x0, xf2, us2, taus2, 400000);
  emit("servo_short_move_2rad", Ts, us2, cumsw(taus2), err2);
}

// ============================================================ 6/7. Dubins
static double mod2pi(double a) {
  a = fmod(a, 2 * PI);
  if (a < 0) a += 2 * PI;
  if (a >= 2 * PI) a -= 2 * PI;
  return a;
}
static void dub_seg(double* q, char type, double L) {
  double th = q[2];
  if (type == 'S') {
    q[0] += L * cos(th);
    q[1] += L * sin(th);
  } else {
    double u = type == 'L' ? 1 : -1;
    q[0] += (sin(th + u * L) - sin(th)) / u;
    q[1] += (cos(th) - cos(th + u * L)) / u;
    q[2] = th + u * L;
  }
}
struct DPath {
  string w;
  double a[3];
  double len;
};
static double pose_err(const double* q0, const DPath& p, const double* q1) {
  double q[3] = {q0[0], q0[1], q0[2]};
  for (int i = 0; i < 3; ++i) dub_seg(q, p.w[i], p.a[i]);
  double d = q[2] - q1[2];
  return std::max(std::max(fabs(q[0] - q1[0]), fabs(q[1] - q1[1])), fabs(atan2(sin(d), cos(d))));
}
// geometric construction (tangent lines / tangent circles), both CCC middle circles
static vector<DPath> dubins_all(const double* q0, const double* q1) {
  vector<DPath> out;
  auto cL = [](const double* q, double* c) {
    c[0] = q[0] - sin(q[2]);
    c[1] = q[1] + cos(q[2]);
  };
  auto cR = [](const double* q, double* c) {
    c[0] = q[0] + sin(q[2]);
    c[1] = q[1] - cos(q[2]);
  };
  double th0 = q0[2], th1 = q1[2];
  double a[2], b[2];
  auto push = [&](const char* w, double t, double p, double q) {
    DPath d{w, {t, p, q}, t + p + q};
    if (pose_err(q0, d, q1) < 1e-9) out.push_back(d);
  };
  // LSL
  cL(q0, a);
  cL(q1, b);
  {
    double dx = b[0] - a[0], dy = b[1] - a[1], l = hypot(dx, dy), ps = atan2(dy, dx);
    push("LSL", mod2pi(ps - th0), l, mod2pi(th1 - ps));
  }
  // RSR
  cR(q0, a);
  cR(q1, b);
  {
    double dx = b[0] - a[0], dy = b[1] - a[1], l = hypot(dx, dy), ps = atan2(dy, dx);
    push("RSR", mod2pi(th0 - ps), l, mod2pi(ps - th1));
  }
  // LSR
  cL(q0, a);
  cR(q1, b);
  {
    double dx = b[0] - a[0], dy = b[1] - a[1], D = hypot(dx, dy);
    if (D >= 2) {
      double l = sqrt(D * D - 4), ps = atan2(dy, dx) + atan2(2, l);
      push("LSR", mod2pi(ps - th0), l, mod2pi(ps - th1));
    }
  }
  // RSL
  cR(q0, a);
  cL(q1, b);
  {
    double dx = b[0] - a[0], dy = b[1] - a[1], D = hypot(dx, dy);
    if (D >= 2) {
      double l = sqrt(D * D - 4), ps = atan2(dy, dx) - atan2(2, l);
      push("RSL", mod2pi(th0 - ps), l, mod2pi(th1 - ps));
    }
  }
  // LRL / RLR
  for (int typ = 0; typ < 2; ++typ) {
    if (typ == 0) {
      cL(q0, a);
      cL(q1, b);
    } else {
      cR(q0, a);
      cR(q1, b);
    }
    double dx = b[0] - a[0], dy = b[1] - a[1], D = hypot(dx, dy);
    if (D > 4 || D < 1e-12) continue;
    double h = sqrt(std::max(0.0, 4 - D * D / 4));
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      double cm[2] = {(a[0] + b[0]) / 2 - sgn * h * dy / D, (a[1] + b[1]) / 2 + sgn * h * dx / D};
      if (typ == 0) {
        double s1x = (cm[0] - a[0]) / 2, s1y = (cm[1] - a[1]) / 2;  // (sin psi1, -cos psi1)
        double s2x = (cm[0] - b[0]) / 2, s2y = (cm[1] - b[1]) / 2;  // (sin psi2, -cos psi2)
        double p1 = atan2(s1x, -s1y), p2 = atan2(s2x, -s2y);
        push("LRL", mod2pi(p1 - th0), mod2pi(p1 - p2), mod2pi(th1 - p2));
      } else {
        double s1x = (a[0] - cm[0]) / 2, s1y = (a[1] - cm[1]) / 2;
        double s2x = (b[0] - cm[0]) / 2, s2y = (b[1] - cm[1]) / 2;
        double p1 = atan2(s1x, -s1y), p2 = atan2(s2x, -s2y);
        push("RLR", mod2pi(th0 - p1), mod2pi(p2 - p1), mod2pi(p2 - th1));
      }
    }
  }
  return out;
}
// independent check: Newton on (t,p,q) of each word with exact forward map, many starts
static double dubins_newton_min(const double* q0, const double* q1, string& wbest, DPath& pbest) {
  const char* words[6] = {"LSL", "RSR", "LSR", "RSL", "RLR", "LRL"};
  double best = INFINITY;
  for (auto w : words) {
    string W(w);
    ResFn F = [&](const vector<double>& v, vector<double>& r) -> bool {
      double q[3] = {q0[0], q0[1], q0[2]};
      for (int i = 0; i < 3; ++i) dub_seg(q, W[i], v[i]);
      double d = q[2] - q1[2];
      r = {q[0] - q1[0], q[1] - q1[1], atan2(sin(d), cos(d))};
      return true;
    };
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        for (int k = 0; k < 6; ++k) {
          NOut no = newton(F, {0.2 + 1.05 * i, 0.2 + 1.05 * j, 0.2 + 1.05 * k}, 40, 1e-13);
          if (!no.ok) continue;
          DPath d{W, {0, 0, 0}, 0};
          bool valid = true;
          for (int s = 0; s < 3; ++s) {
            if (W[s] == 'S') {
              if (no.v[s] < -1e-12) valid = false;
              d.a[s] = std::max(0.0, no.v[s]);
            } else d.a[s] = mod2pi(no.v[s] + 1e-14) - 1e-14 > 0 ? mod2pi(no.v[s]) : 0;
          }
          if (!valid) continue;
          d.len = d.a[0] + d.a[1] + d.a[2];
          if (pose_err(q0, d, q1) > 1e-9) continue;
          if (d.len < best) {
            best = d.len;
            wbest = W;
            pbest = d;
          }
        }
  }
  return best;
}
static void dubins_emit(const string& name, const double* q0, const double* q1, const DPath& p) {
  Car C;
  vector<double> us, taus;
  for (int i = 0; i < 3; ++i)
    if (p.a[i] > 1e-12) {
      us.push_back(p.w[i] == 'L' ? 1 : (p.w[i] == 'R' ? -1 : 0));
      taus.push_back(p.a[i]);
    }
  double err = resim_err(C, vector<double>(q0, q0 + 3), vector<double>(q1, q1 + 3), us, taus, 400000, 2);
  emit(name, p.len, us, cumsw(taus), err);
}
static void dubins() {
  if (!g_json) printf("# ---- 6. dubins_turn_around\n");
  double q0[3] = {0, 0, 0}, q1[3] = {-3, 2, PI};
  vector<DPath> all = dubins_all(q0, q1);
  std::sort(all.begin(), all.end(), [](const DPath& a, const DPath& b) { return a.len < b.len; });
  for (auto& p : all)
    note("%s  (%.12g, %.12g, %.12g)  length %.15g", p.w.c_str(), p.a[0], p.a[1], p.a[2], p.len);
  string wb;
  DPath pb;
  double Ln = dubins_newton_min(q0, q1, wb, pb);
  note(
      "independent Newton over all six words (216 starts each): min length %.15g (%s), |diff|=%.1e; "
      "pi+3=%.15g",
      Ln, wb.c_str(), fabs(Ln - all[0].len), PI + 3);
  note(
      "PMP: H=1+p1 cos th+p2 sin th+p3 u, p1,p2 const, p3'=p1 sin th-p2 cos th; straight segment = singular "
      "arc p3=0, u=0");
  dubins_emit("dubins_turn_around", q0, q1, all[0]);

  if (!g_json) printf("# ---- 7. dubins_free_heading\n");
  double P[2] = {2, 3};
  // closed form CS: left circle centre (0,1)
  double cx = 0, cy = 1, dx = P[0] - cx, dy = P[1] - cy, d = hypot(dx, dy), l = sqrt(d * d - 1);
  double psi = atan2(dy, dx) + atan2(1, l);  // heading of the tangent
  double tL = mod2pi(psi), LS = tL + l;
  note("LS closed form: d=%.15g tangent=%.15g arc=%.15g (=pi/4+atan(1/sqrt7)=%.15g) final heading %.15g", d,
       l, tL, PI / 4 + atan(1 / sqrt(7.0)), psi);
  double rcx = 0, rcy = -1, rdx = P[0] - rcx, rdy = P[1] - rcy, rd = hypot(rdx, rdy), rl = sqrt(rd * rd - 1);
  double rpsi = atan2(rdy, rdx) - atan2(1, rl), tR = mod2pi(-rpsi), RS = tR + rl;
  note("RS alternative: arc=%.12g tangent=%.12g length %.15g", tR, rl, RS);
  // brute force over final heading
  auto dmin = [&](double th) {
    double g[3] = {P[0], P[1], th};
    auto v = dubins_all(q0, g);
    double m = INFINITY;
    for (auto& p : v) m = std::min(m, p.len);
    return m;
  };
  double bth = 0, bl = INFINITY;
  for (int i = 0; i < 72000; ++i) {
    double th = 2 * PI * i / 72000;
    double v = dmin(th);
    if (v < bl) {
      bl = v;
      bth = th;
    }
  }
  double a = bth - 2 * PI / 72000, b = bth + 2 * PI / 72000, gr = (sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 100; ++it) {
    double c1 = b - gr * (b - a), c2 = a + gr * (b - a);
    if (dmin(c1) < dmin(c2)) b = c2;
    else a = c1;
  }
  double thb = 0.5 * (a + b), lb = dmin(thb);
  note(
      "brute force over final heading (72000 grid + golden section, six words each): min %.15g at heading "
      "%.12g; |diff to LS|=%.1e",
      lb, thb, fabs(lb - LS));
  note(
      "PMP free heading: p3(T)=0 -> path ends on a singular (straight) arc or at a switch; CS with the "
      "tangent is the extremal");
  DPath p{"LSL", {tL, l, 0}, LS};
  double q1f[3] = {P[0], P[1], psi};
  dubins_emit("dubins_free_heading", q0, q1f, p);
}

// ============================================================ 8. double/triple integrator checks
static void integrators() {
  if (!g_json) printf("# ---- 8. double / triple integrator checks\n");
  DI D;
  TI Tr;
  BasisFn phi2 = [](double t, double* a) {
    a[0] = 1;
    a[1] = t;
  };
  BasisFn Phi2 = [](double t, double* a) {
    a[0] = t;
    a[1] = t * t / 2;
  };
  // (a)
  {
    vector<double> x0 = {0, 0}, xf = {4, 0}, us = {1, -1}, taus = {2, 2};
    double Tb;
    CSOut ob;
    vector<double> vb;
    int nc, nd;
    cs_multistart(D, x0, xf, 1000, 1, 8, 3, 21, 4000, 100000, Tb, ob, vb, nc, nd);
    note("costate shooting 1000 starts: %d converged, %d distinct T, min T=%.15g (|T-4|=%.1e) switch %.15g",
         nc, nd, Tb, fabs(Tb - 4), ob.sw.empty() ? -1 : ob.sw[0]);
    MomOut mo = moment_kkt(2, phi2, Phi2, {0, -4}, 1, {1.5}, 3.5);
    note("moment KKT (int u=0, int t u=-4): T=%.15g sw=%.15g certificate %s", mo.T, mo.sw[0],
         mo.sign_ok ? "yes" : "NO");
    emit("double_integrator_a", 4, us, cumsw(taus), resim_err(D, x0, xf, us, taus));
  }
  // (b) |x2|<=1
  {
    vector<double> x0 = {0, 0}, xf = {4, 0}, us = {1, 0, -1}, taus = {1, 3, 1};
    note(
        "closed form: accelerate 1 s (0.5), boundary arc v=1 (u=0) 3 s, brake 1 s (0.5); optimal by "
        "v(x)<=min(sqrt(2x),1,sqrt(2(4-x)))");
    emit("double_integrator_vbound_b", 5, us, cumsw(taus), resim_err(D, x0, xf, us, taus));
  }
  // (c)
  {
    vector<double> x0 = {0, 1}, xf = {-2, 0};
    double s = sqrt(2.5), T = 1 + 2 * s;
    vector<double> us = {-1, 1}, taus = {1 + s, s};
    double Tb;
    CSOut ob;
    vector<double> vb;
    int nc, nd;
    cs_multistart(D, x0, xf, 1000, 1, 8, 3, 22, 4000, 100000, Tb, ob, vb, nc, nd);
    note(
        "costate shooting 1000 starts: %d converged, %d distinct T, min T=%.15g (|T-(1+2sqrt2.5)|=%.1e), "
        "first u=%+.0f",
        nc, nd, Tb, fabs(Tb - T), ob.u0);
    MomOut mo = moment_kkt(2, phi2, Phi2, {-1, 2}, -1, {2.5}, 4.0);
    note("moment KKT (int u=-1, int t u=2): T=%.15g sw=%.15g certificate %s", mo.T, mo.sw[0],
         mo.sign_ok ? "yes" : "NO");
    emit("double_integrator_c", T, us, cumsw(taus), resim_err(D, x0, xf, us, taus));
  }
  // (d) triple integrator
  {
    vector<double> x0 = {0, 0, 0}, xf = {1, 0, 0};
    double T = cbrt(32.0);
    vector<double> us = {1, -1, 1}, taus = {T / 4, T / 2, T / 4};
    double Tb;
    CSOut ob;
    vector<double> vb;
    int nc, nd;
    cs_multistart(Tr, x0, xf, 1000, 1, 8, 3, 23, 4000, 100000, Tb, ob, vb, nc, nd);
    note(
        "costate shooting 1000 starts: %d converged, %d distinct T, min T=%.15g (|T-32^(1/3)|=%.1e) switches "
        "%.12g %.12g",
        nc, nd, Tb, fabs(Tb - T), ob.sw.size() > 0 ? ob.sw[0] : -1, ob.sw.size() > 1 ? ob.sw[1] : -1);
    BasisFn phi3 = [](double t, double* a) {
      a[0] = 1;
      a[1] = t;
      a[2] = t * t;
    };
    BasisFn Phi3 = [](double t, double* a) {
      a[0] = t;
      a[1] = t * t / 2;
      a[2] = t * t * t / 3;
    };
    MomOut mo = moment_kkt(3, phi3, Phi3, {0, 0, 2}, 1, {0.7, 2.3}, 3.0);
    note("moment KKT (int u=0, int t u=0, int t^2 u=2): T=%.15g sw=%.15g %.15g certificate %s", mo.T,
         mo.sw[0], mo.sw[1], mo.sign_ok ? "yes" : "NO");
    emit("triple_integrator_d", T, us, cumsw(taus), resim_err(Tr, x0, xf, us, taus));
  }
}

// ============================================================ main
static void json_str(const string& s) {
  putchar('"');
  for (char c : s) {
    if (c == '"' || c == '\\') putchar('\\');
    putchar(c);
  }
  putchar('"');
}
int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (!strcmp(argv[i], "--json")) g_json = true;
  string only = "";
  for (int i = 1; i < argc; ++i)
    if (strncmp(argv[i], "--only=", 7) == 0) only = argv[i] + 7;
  if (!g_json) printf("# name  T*  arcs  switch_times...  terminal_error   ('#' lines: derivation checks)\n");
  auto want = [&](const char* s) { return only.empty() || only == s; };
  if (want("harmonic")) harmonic();
  if (want("lag")) stiff_lag();
  if (want("pendulum")) pendulum();
  if (want("servo")) servo();
  if (want("twomass")) two_mass();
  if (want("dubins")) dubins();
  if (want("integrators")) integrators();
  if (g_json) {
    printf("[\n");
    for (size_t i = 0; i < g_recs.size(); ++i) {
      const Rec& r = g_recs[i];
      printf("  {\"name\": ");
      json_str(r.name);
      printf(", \"T\": %.16g, \"arcs\": %d, \"controls\": [", r.T, (int)r.us.size());
      for (size_t j = 0; j < r.us.size(); ++j) printf("%s%.16g", j ? ", " : "", r.us[j]);
      printf("], \"switch_times\": [");
      for (size_t j = 0; j < r.sw.size(); ++j) printf("%s%.16g", j ? ", " : "", r.sw[j]);
      printf("], \"terminal_error\": %.3e, \"notes\": [", r.err);
      for (size_t j = 0; j < r.notes.size(); ++j) {
        if (j) printf(", ");
        json_str(r.notes[j]);
      }
      printf("]}%s\n", i + 1 < g_recs.size() ? "," : "");
    }
    printf("]\n");
  }
  return 0;
}
