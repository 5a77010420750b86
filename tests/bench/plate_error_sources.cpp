// Oscillating plate / cantilever: a standalone replica of the solid scheme for measuring where
// the plate period's error comes from (issue 3). Not built by CMake and not a test: a study
// tool. It reproduces solver/src/schemes/solid_scheme.cpp (updated-Lagrangian, Bonet-Lok
// correction, Jaumann with the Hughes-Winget rotation, artificial stress and viscosity, clamp,
// equal steps to 2 ms outputs) and gives the same period, 0.2737 s at H/dx = 10, and adds
// switches for each suspect: alpha= eps= (artificial viscosity / stress), hfac= (h / dx),
// clamp= (clamped columns), kernel=1 (Wendland C2), Bgrad=/Bdiv= (the correction in the
// gradient / the divergence), rhotr=1 (continuity from the corrected trace), tl=1
// (total-Lagrangian, St Venant-Kirchhoff, corrected reference gradient), hg= (Ganzenmueller
// hourglass control), q2=1 (second-order, quadratic weighted-least-squares gradient, with its
// conjugate force), g= damp= tend= vf=0 (static cantilever under a body force), cmode=1
// (with tl=1 q2=1: the clamp as a Dirichlet face, clamped particles carrying the odd mirror of
// the free displacement and no strain energy; cmode=2: no strain energy, u = 0, unstable).
//   g++ -O3 -I/usr/include/eigen3 tests/bench/plate_error_sources.cpp -o plate
//   ./plate res=10 tl=1 q2=1 alpha=0 eps=0 cmode=1
// Results: README.md, "Elastic solid: what limits the plate period".
// Standalone replica of the solid scheme for measuring the plate period's error sources.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>
using Real = double;
using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;
struct Opt {
  int res = 10;
  double alpha = 0.1, eps = 0.3, hfac = 1.3;
  int clampcols = 4;
  bool Bgrad = true, Bdiv = true, rhoTrace = false;
  double vf = 0.01;
  double periods = 1.8;
  bool tl = false;
  int kernel = 0;
  double dtfac = 0.25;
  bool fixdx = false;
  double hg = 0;
  int q2 = 0;
  double g = 0, damp = 0, tend = 0;
  int cmode = 0;
};
const double kL = 0.2, kH = 0.02, kE = 2e6, kNu = 0.3975, kRho = 1000, kKL = 1.875;
double modeShape(double x) {
  const double k = kKL / kL, kl = kKL;
  return (sin(kl) + sinh(kl)) * (cos(k * x) - cosh(k * x)) -
         (cos(kl) + cosh(kl)) * (sin(k * x) - sinh(k * x));
}
struct Kern {
  double h, s;
  int type;
  Kern(double h_, int t) : h(h_), type(t) {
    s = t == 0 ? 10.0 / (7 * M_PI * h * h) : 7.0 / (4 * M_PI * h * h);
  }
  double W(double r) const {
    double q = r / h;
    if (type == 0) {
      if (q < 1) return s * (1 - 1.5 * q * q + 0.75 * q * q * q);
      if (q < 2) {
        double a = 2 - q;
        return s * 0.25 * a * a * a;
      }
      return 0;
    }
    if (q >= 2) return 0;
    double a = 1 - 0.5 * q;
    return s * a * a * a * a * (1 + 2 * q);
  }
  double dW(double r) const {
    double q = r / h;
    if (type == 0) {
      if (q < 1) return s / h * (-3 * q + 2.25 * q * q);
      if (q < 2) {
        double a = 2 - q;
        return -s / h * 0.75 * a * a;
      }
      return 0;
    }
    if (q >= 2) return 0;
    double a = 1 - 0.5 * q;
    return -5 * s / h * q * a * a * a;
  }
};
struct S4 {
  double xx = 0, xy = 0, yy = 0, zz = 0;
};
int main(int argc, char** argv) {
  Opt o;
  for (int a = 1; a < argc; a++) {
    char k[64];
    double v;
    if (sscanf(argv[a], "%63[^=]=%lf", k, &v) != 2) continue;
    std::string s = k;
    if (s == "res")
      o.res = v;
    else if (s == "alpha")
      o.alpha = v;
    else if (s == "eps")
      o.eps = v;
    else if (s == "hfac")
      o.hfac = v;
    else if (s == "clamp")
      o.clampcols = v;
    else if (s == "Bgrad")
      o.Bgrad = v;
    else if (s == "Bdiv")
      o.Bdiv = v;
    else if (s == "rhotr")
      o.rhoTrace = v;
    else if (s == "vf")
      o.vf = v;
    else if (s == "periods")
      o.periods = v;
    else if (s == "tl")
      o.tl = v;
    else if (s == "kernel")
      o.kernel = v;
    else if (s == "dtfac")
      o.dtfac = v;
    else if (s == "hg")
      o.hg = v;
    else if (s == "q2")
      o.q2 = v;
    else if (s == "g")
      o.g = v;
    else if (s == "damp")
      o.damp = v;
    else if (s == "tend")
      o.tend = v;
    else if (s == "cmode")
      o.cmode = v;
  }
  const double dx = kH / o.res, clamp = o.clampcols * dx, h = o.hfac * dx;
  Kern K(h, o.kernel);
  const double G = kE / (2 * (1 + kNu)), Kb = 2 * G * (1 + kNu) / (3 * (1 - 2 * kNu)),
               c = sqrt((Kb + 4 * G / 3) / kRho), c0 = sqrt(Kb / kRho);
  std::vector<Vec2> x, v;
  std::vector<char> cl;
  std::vector<double> rho, m;
  int mx = lround((clamp + kL) / dx), my = o.res;
  for (int j = 0; j < my; j++)
    for (int i = 0; i < mx; i++) {
      Vec2 p((i + 0.5) * dx, 0.09 + (j + 0.5) * dx);
      x.push_back(p);
      bool c_ = p.x() < clamp;
      cl.push_back(c_);
      double s_ = std::max(0.0, p.x() - clamp);
      v.push_back(c_ ? Vec2(0, 0) : Vec2(0, o.vf * c0 * modeShape(s_) / modeShape(kL)));
      rho.push_back(kRho);
      m.push_back(kRho * dx * dx);
    }
  int n = x.size();
  std::vector<S4> S(n);
  std::vector<Vec2> x0 = x;
  std::vector<int> tip;
  for (int i = 0; i < n; i++)
    if (x[i].x() > (mx - 1) * dx) tip.push_back(i);
  double tiprest = 0;
  for (int i : tip) tiprest += x[i].y();
  tiprest /= tip.size();
  double W_dx = K.W(dx);
  double sup = 2 * h;
  // neighbour lists (rebuilt each step, brute via grid)
  std::vector<std::vector<int>> nb(n);
  auto build = [&](const std::vector<Vec2>& X) {
    for (auto& l : nb) l.clear();  // simple O(n*k) via bins
    double cs = sup;
    int nxc = int(1 + 0.4 / cs), nyc = int(1 + 0.4 / cs);
    std::vector<std::vector<int>> cells(nxc * nyc);
    for (int i = 0; i < n; i++) {
      int cx = std::clamp(int((X[i].x() + 0.1) / cs), 0, nxc - 1),
          cy = std::clamp(int((X[i].y() + 0.1) / cs), 0, nyc - 1);
      cells[cx + nxc * cy].push_back(i);
    }
    for (int i = 0; i < n; i++) {
      int cx = std::clamp(int((X[i].x() + 0.1) / cs), 0, nxc - 1),
          cy = std::clamp(int((X[i].y() + 0.1) / cs), 0, nyc - 1);
      for (int a = std::max(0, cx - 1); a <= std::min(nxc - 1, cx + 1); a++)
        for (int b = std::max(0, cy - 1); b <= std::min(nyc - 1, cy + 1); b++)
          for (int j : cells[a + nxc * b])
            if (j != i && (X[i] - X[j]).squaredNorm() < sup * sup) nb[i].push_back(j);
    }
  };
  std::vector<Mat2> B(n), L(n), sig(n), R(n), F(n);
  std::vector<double> drho(n);
  std::vector<Vec2> acc(n);
  typedef Eigen::Matrix<double, 5, 1> V5t;
  typedef Eigen::Matrix<double, 5, 5> M5t;
  std::vector<std::vector<Vec2>> G0(n);
  if (o.tl && o.q2) {
    build(x0);
    for (int i = 0; i < n; i++) {
      M5t A = M5t::Zero();
      for (int j : nb[i]) {
        Vec2 r = x0[j] - x0[i];
        double w = K.W(r.norm()) * m[j] / kRho;
        V5t p;
        p << r.x(), r.y(), 0.5 * r.x() * r.x(), r.x() * r.y(), 0.5 * r.y() * r.y();
        A += w * p * p.transpose();
      }
      Eigen::Matrix<double, 2, 5> C = A.inverse().topRows<2>();
      for (int j : nb[i]) {
        Vec2 r = x0[j] - x0[i];
        double w = K.W(r.norm()) * m[j] / kRho;
        V5t p;
        p << r.x(), r.y(), 0.5 * r.x() * r.x(), r.x() * r.y(), 0.5 * r.y() * r.y();
        G0[i].push_back(w * C * p);
      }
    }
  } else if (o.tl) {
    build(x0);
    for (int i = 0; i < n; i++) {
      Mat2 M = Mat2::Zero();
      for (int j : nb[i]) {
        Vec2 r = x0[i] - x0[j];
        double rr = r.norm();
        M += m[j] / kRho * (-r) * (K.dW(rr) / rr * r).transpose();
      }
      B[i] = M.inverse();
    }
  }
  double dt0 = o.dtfac * h / c, tout = 0.002, t = 0,
         tend = o.tend > 0 ? o.tend : o.periods * 0.2541;
  std::vector<double> ts, tipy;
  ts.push_back(0);
  tipy.push_back(0);
  double lambda = Kb - 2 * G / 3;
  double emin = 1e9;
  int frame = 1;
  while (t < tend - 1e-12) {
    double tf = frame * tout;
    long sl = (long)ceil((tf - t) / dt0 - 1e-9);
    double dt = sl <= 1 ? tf - t : (tf - t) / sl;
    if (!o.tl) {
      build(x);
      typedef Eigen::Matrix<double, 5, 1> V5;
      typedef Eigen::Matrix<double, 5, 5> M5;
      typedef Eigen::Matrix<double, 2, 5> M25;
      static std::vector<M25> C;
      C.resize(n);
      if (o.q2) {
        for (int i = 0; i < n; i++) {
          M5 A = M5::Zero();
          for (int j : nb[i]) {
            Vec2 r = x[j] - x[i];
            double w = K.W(r.norm()) * m[j] / rho[j];
            V5 p;
            p << r.x(), r.y(), 0.5 * r.x() * r.x(), r.x() * r.y(), 0.5 * r.y() * r.y();
            A += w * p * p.transpose();
          }
          C[i] = A.inverse().topRows<2>();
        }
        for (int i = 0; i < n; i++) {
          Mat2 Gm = Mat2::Zero();
          for (int j : nb[i]) {
            Vec2 r = x[j] - x[i];
            double w = K.W(r.norm()) * m[j] / rho[j];
            V5 p;
            p << r.x(), r.y(), 0.5 * r.x() * r.x(), r.x() * r.y(), 0.5 * r.y() * r.y();
            Vec2 G = w * C[i] * p;
            Gm += (v[j] - v[i]) * G.transpose();
          }
          L[i] = Gm;
          drho[i] = -rho[i] * L[i].trace();
          B[i].setIdentity();
          if (o.q2 == 2) {
            Mat2 M = Mat2::Zero();
            for (int j : nb[i]) {
              Vec2 r = x[i] - x[j];
              double rr = r.norm();
              Vec2 g = K.dW(rr) / rr * r;
              M += m[j] / rho[j] * (-r) * g.transpose();
            }
            B[i] = M.inverse();
          }
        }
      } else
        for (int i = 0; i < n; i++) {
          Mat2 M = Mat2::Zero(), Gm = Mat2::Zero();
          double s = 0;
          for (int j : nb[i]) {
            Vec2 r = x[i] - x[j];
            double rr = r.norm();
            Vec2 g = K.dW(rr) / rr * r;
            double V = m[j] / rho[j];
            M += V * (-r) * g.transpose();
            Gm += V * (v[j] - v[i]) * g.transpose();
            s += V * (v[i] - v[j]).dot(g);
          }
          B[i] = (o.Bgrad || o.Bdiv) && std::abs(M.determinant()) > 1e-3 ? Mat2(M.inverse())
                                                                         : Mat2::Identity();
          L[i] = Gm * (o.Bgrad ? B[i] : Mat2::Identity());
          drho[i] = o.rhoTrace ? -rho[i] * L[i].trace() : rho[i] * s;
        }
      for (int i = 0; i < n; i++) {
        Mat2 w = 0.5 * (L[i] - L[i].transpose());
        Mat2 I = Mat2::Identity();
        Mat2 Q = (I - 0.5 * dt * w).inverse() * (I + 0.5 * dt * w);
        Mat2 si;
        si << S[i].xx, S[i].xy, S[i].xy, S[i].yy;
        Mat2 ss = Q * si * Q.transpose();
        double exx = L[i](0, 0), eyy = L[i](1, 1), exy = 0.5 * (L[i](0, 1) + L[i](1, 0)),
               th = (exx + eyy) / 3;
        S[i] = {ss(0, 0) + dt * 2 * G * (exx - th), 0.5 * (ss(0, 1) + ss(1, 0)) + dt * 2 * G * exy,
                ss(1, 1) + dt * 2 * G * (eyy - th), S[i].zz + dt * 2 * G * (-th)};
        rho[i] += dt * drho[i];
        double p = Kb * (rho[i] / kRho - 1);
        Mat2 sn;
        sn << S[i].xx, S[i].xy, S[i].xy, S[i].yy;
        sig[i] = sn - p * I;
        R[i].setZero();
        if (o.eps > 0) {
          double sxx = sig[i](0, 0), syy = sig[i](1, 1), sxy = sig[i](0, 1);
          double the = 0.5 * atan2(2 * sxy, sxx - syy), cc = cos(the), s_ = sin(the);
          double p1 = cc * cc * sxx + 2 * cc * s_ * sxy + s_ * s_ * syy,
                 p2 = s_ * s_ * sxx - 2 * cc * s_ * sxy + cc * cc * syy;
          double kk = -o.eps / (rho[i] * rho[i]);
          double r1 = p1 > 0 ? kk * p1 : 0, r2 = p2 > 0 ? kk * p2 : 0;
          R[i] << cc * cc * r1 + s_ * s_ * r2, cc * s_ * (r1 - r2), cc * s_ * (r1 - r2),
              s_ * s_ * r1 + cc * cc * r2;
        }
      }
      Mat2 Bd;
      for (int i = 0; i < n; i++) {
        Mat2 si = sig[i] * (o.Bdiv ? B[i] : Mat2::Identity()) / (rho[i] * rho[i]);
        Vec2 a = Vec2::Zero();
        for (int j : nb[i]) {
          Vec2 r = x[i] - x[j];
          double rr = r.norm();
          Vec2 g = K.dW(rr) / rr * r;
          Mat2 pr = si + sig[j] * (o.Bdiv ? B[j] : Mat2::Identity()) / (rho[j] * rho[j]);
          if (o.eps > 0) {
            double f = K.W(rr) / W_dx;
            pr += f * f * f * f * (R[i] + R[j]);
          }
          if (o.alpha > 0) {
            double vr = (v[i] - v[j]).dot(r);
            if (vr < 0) {
              double mu = h * vr / (rr * rr + 0.01 * h * h);
              pr += (o.alpha * c * mu / (0.5 * (rho[i] + rho[j]))) * Mat2::Identity();
            }
          }
          if (o.q2 == 1) {
            Vec2 rr2 = x[j] - x[i];
            double Vi = m[i] / rho[i], Vj = m[j] / rho[j];
            double wi = K.W(rr) * Vj, wj = K.W(rr) * Vi;
            V5 p;
            p << rr2.x(), rr2.y(), 0.5 * rr2.x() * rr2.x(), rr2.x() * rr2.y(),
                0.5 * rr2.y() * rr2.y();
            V5 q;
            q << -rr2.x(), -rr2.y(), 0.5 * rr2.x() * rr2.x(), rr2.x() * rr2.y(),
                0.5 * rr2.y() * rr2.y();
            Vec2 Gij = wi * C[i] * p, Gji = wj * C[j] * q;
            a += (Vi * sig[i] * Gij - Vj * sig[j] * Gji) / m[i];
            Mat2 ex = pr - sig[i] / (rho[i] * rho[i]) - sig[j] / (rho[j] * rho[j]);
            a += m[j] * ex * g;
          } else
            a += m[j] * pr * g;
        }
        acc[i] = a;
      }
    } else {
      // total Lagrangian: F = (sum V0 (x_j-x_i) (x) grad0 W) B0; St Venant-Kirchhoff plane strain,
      // P = F S2; a = 1/rho0 sum V0 (P_i B0_i + P_j B0_j) grad0 W
      std::vector<Mat2> P(n);
      if (o.q2) {
        // cmode=1: clamped particles carry the odd mirror of the free displacement across the
        // clamp face (u = 0 on the face, not at the last clamped column) and no strain energy;
        // cmode=2: u = 0 on them (as cmode=0) but no strain energy.
        std::vector<Vec2> u(n);
        for (int i = 0; i < n; i++) u[i] = x[i] - x0[i];
        auto mirror = [&](int k) {
          int ii = k % mx, jj = k / mx;
          return jj * mx + (2 * o.clampcols - 1 - ii);
        };
        if (o.cmode == 1)
          for (int i = 0; i < n; i++)
            if (cl[i]) u[i] = -(x[mirror(i)] - x0[mirror(i)]);
        for (int i = 0; i < n; i++) {
          Mat2 Fm = Mat2::Identity();
          for (size_t k = 0; k < nb[i].size(); k++) {
            int j = nb[i][k];
            Fm += (u[j] - u[i]) * G0[i][k].transpose();
          }
          F[i] = Fm;
          Mat2 E = 0.5 * (Fm.transpose() * Fm - Mat2::Identity());
          P[i] = Fm * (lambda * E.trace() * Mat2::Identity() + 2 * G * E);
          if (o.cmode && cl[i]) P[i].setZero();
        }
        std::vector<Vec2> extra(n, Vec2::Zero());
        if (o.cmode == 1)
          for (int k = 0; k < n; k++)
            for (size_t l = 0; l < nb[k].size(); l++) {
              int gg = nb[k][l];
              if (cl[gg] && !cl[k]) extra[mirror(gg)] += m[k] / kRho * P[k] * G0[k][l];
            }
        for (int i = 0; i < n; i++) {
          Vec2 a = Vec2::Zero();
          double Vi = m[i] / kRho;
          for (size_t k = 0; k < nb[i].size(); k++) {
            int j = nb[i][k];
            double Vj = m[j] / kRho;  // find G0_ji
            Vec2 Gji = Vec2::Zero();
            for (size_t l = 0; l < nb[j].size(); l++)
              if (nb[j][l] == i) {
                Gji = G0[j][l];
                break;
              }
            a += (Vi * P[i] * G0[i][k] - Vj * P[j] * Gji) / m[i];
          }
          acc[i] = a + extra[i] / m[i];
        }
      } else
        for (int i = 0; i < n; i++) {
          Mat2 Fm = Mat2::Zero();
          for (int j : nb[i]) {
            Vec2 r = x0[i] - x0[j];
            double rr = r.norm();
            Vec2 g = K.dW(rr) / rr * r;
            Fm += m[j] / kRho * (x[j] - x[i]) * g.transpose();
          }
          F[i] = Fm * B[i];
          Mat2 E = 0.5 * (F[i].transpose() * F[i] - Mat2::Identity());
          Mat2 S2 = lambda * E.trace() * Mat2::Identity() + 2 * G * E;
          P[i] = F[i] * S2;
        }
      if (!o.q2)
        for (int i = 0; i < n; i++) {
          Vec2 a = Vec2::Zero();
          for (int j : nb[i]) {
            Vec2 r = x0[i] - x0[j];
            double rr = r.norm();
            Vec2 g = K.dW(rr) / rr * r;
            Mat2 pr = P[i] * B[i] + P[j] * B[j];
            a += m[j] / kRho * pr * g / kRho;
            if (o.alpha > 0) {
              Vec2 rc = x[i] - x[j];
              double vr = (v[i] - v[j]).dot(rc);
              if (vr < 0) {
                double mu = h * vr / (rc.squaredNorm() + 0.01 * h * h);
                a += -m[j] * (-o.alpha * c * mu / kRho) * g * 0;
              }
            }
          }
          if (o.hg > 0) {
            for (int j : nb[i]) {
              Vec2 X = x0[j] - x0[i];
              double R0 = X.norm();
              Vec2 xr = x[j] - x[i];
              double r = xr.norm();
              double di = (F[i] * X - xr).dot(xr) / r, dj = (F[j] * X - xr).dot(xr) / r;
              double Vi = m[i] / kRho, Vj = m[j] / kRho;
              a += -0.5 * o.hg * Vj * K.W(R0) / (R0 * R0) * kE * (di + dj) * xr / r / kRho;
            }
          }
          acc[i] = a;
        }
    }
    for (int i = 0; i < n; i++) {
      if (cl[i]) {
        v[i].setZero();
        continue;
      }
      v[i] = (v[i] + dt * (acc[i] - Vec2(0, o.g))) / (1 + o.damp * dt);
      x[i] += dt * v[i];
    }
    t += dt;
    if (sl <= 1) {
      t = tf;
      frame++;
      double y = 0;
      for (int i : tip) y += x[i].y();
      ts.push_back(t);
      tipy.push_back(y / tip.size() - tiprest);
      double dmin = 1e9;
      for (int i = 0; i < n; i++)
        for (int j : nb[i]) dmin = std::min(dmin, (x[i] - x[j]).norm());
      emin = std::min(emin, dmin / dx);
      if (!std::isfinite(y)) {
        printf("blowup at t=%g\n", t);
        return 1;
      }
    }
  }
  std::vector<double> cr, pk;
  double peak = 0;
  for (size_t k = 1; k < tipy.size(); k++) {
    double a = tipy[k - 1], b = tipy[k];
    if (std::abs(b) > std::abs(peak)) peak = b;
    if ((a < 0 && b >= 0) || (a > 0 && b <= 0)) {
      cr.push_back(ts[k - 1] + (ts[k] - ts[k - 1]) * a / (a - b));
      pk.push_back(std::abs(peak));
      peak = 0;
    }
  }
  if (o.g > 0) {
    double Ep = kE / (1 - kNu * kNu);
    double d = 1.5 * kRho * o.g * pow(kL, 4) / (Ep * kH * kH);
    printf("STATIC res=%d hfac=%g tl=%d q2=%d: tip %.5e (t-0.05: %.5e) EB %.5e err %+.2f%%\n",
           o.res, o.hfac, o.tl, o.q2, -tipy.back(), -tipy[tipy.size() - 26], d,
           100 * (-tipy.back() / d - 1));
    return 0;
  }
  printf("crossings:");
  for (double c_ : cr) printf(" %.4f", c_);
  printf("\n");
  double per = 0;
  int mm = 0;
  for (size_t k = 0; k + 2 < cr.size(); k++, mm++) per += cr[k + 2] - cr[k];
  per /= std::max(mm, 1);
  double dec = 0;
  int nd = 0;
  for (size_t k = 0; k + 2 < pk.size(); k++, nd++) dec += 1 - pk[k + 2] / pk[k];
  dec = nd ? dec / nd : 0;
  printf(
      "res=%d alpha=%g eps=%g hfac=%g clamp=%d Bgrad=%d Bdiv=%d rhotr=%d tl=%d kernel=%d hg=%g "
      "q2=%d: period %.4f err %+.2f%% decay %.2f%% amp %.4f mind %.2f n=%d\n",
      o.res, o.alpha, o.eps, o.hfac, o.clampcols, o.Bgrad, o.Bdiv, o.rhoTrace, o.tl, o.kernel, o.hg,
      o.q2, per, 100 * (per / 0.2541 - 1), 100 * dec, *std::max_element(pk.begin(), pk.end()), emin,
      n);
}
