// The numerical stress corpus (cases/*.yaml): uncontrollable-like and undetectable plants,
// marginally stable and stiff ones, weights over 24 decades, singular Q_gt, NCGT games with
// several or no solutions. The first line of each file states what phrisim must do:
//   # expect: ok        exit 0, status ok, and the gains verified here independently
//   # expect: refused   exit 1, status failed, a reason on stderr and in summary.json
//   # expect: either    both are correct answers (an "ok" is verified like above)
// The verification does not use phrisim's solvers: from the resolved scenario (plant, weights,
// alpha) and the reported gains it builds the closed loop of math.md, checks it is Hurwitz,
// solves each player's Lyapunov equation for P (Kronecker form, long double) and checks the
// optimality condition R K = B' P and the Riccati residual -- a gain that passes is the
// stabilising solution (the fixed point of Kleinman's iteration is unique).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {
namespace fs = std::filesystem;
using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;
using LMat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using LVec = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> case_names() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(STRESS_CASES_DIR))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

Mat yaml_matrix(const YAML::Node& n) {
  const size_t rows = n.size(), cols = n[0].size();
  Mat m(rows, cols);
  for (size_t i = 0; i < rows; ++i)
    for (size_t j = 0; j < cols; ++j) m(i, j) = n[i][j].as<double>();
  return m;
}
Vec yaml_vector(const YAML::Node& n) {
  Vec v(n.size());
  for (size_t i = 0; i < n.size(); ++i) v(i) = n[i].as<double>();
  return v;
}
Mat json_matrix(const nlohmann::json& j) {
  Mat m(j.size(), j[0].size());
  for (size_t i = 0; i < j.size(); ++i)
    for (size_t k = 0; k < j[i].size(); ++k) m(i, k) = j[i][k].get<double>();
  return m;
}

// The game of math.md, built here from the resolved scenario.
struct Game {
  Mat A, B;  // B = B_h = B_r
  Mat Qhh, Qhr, Qrh, Qrr, Rh, Rr, Rhr, Rrh;
  Vec ref_h, ref_r;
  double alpha = 0.5;
  std::string type;
};

Game game_from(const YAML::Node& sc) {
  Game g;
  const Mat M = yaml_matrix(sc["plant"]["M"]), D = yaml_matrix(sc["plant"]["D"]),
            K = yaml_matrix(sc["plant"]["K"]);
  const int n = static_cast<int>(M.rows());
  const Mat Minv = M.inverse();
  g.A = Mat::Zero(2 * n, 2 * n);
  g.A.topRightCorner(n, n) = Mat::Identity(n, n);
  g.A.bottomLeftCorner(n, n) = -Minv * K;
  g.A.bottomRightCorner(n, n) = -Minv * D;
  g.B = Mat::Zero(2 * n, n);
  g.B.bottomRows(n) = Minv;
  const YAML::Node w = sc["weights"];
  g.Qhh = yaml_matrix(w["Qhh"]);
  g.Qhr = yaml_matrix(w["Qhr"]);
  g.Qrh = yaml_matrix(w["Qrh"]);
  g.Qrr = yaml_matrix(w["Qrr"]);
  g.Rh = yaml_matrix(w["Rh"]);
  g.Rr = yaml_matrix(w["Rr"]);
  g.Rhr = yaml_matrix(w["Rhr"]);
  g.Rrh = yaml_matrix(w["Rrh"]);
  g.ref_h = yaml_vector(sc["task"]["ref_h"]);
  g.ref_r = yaml_vector(sc["task"]["ref_r"]);
  g.alpha = sc["controller"]["alpha"].as<double>();
  g.type = sc["controller"]["type"].as<std::string>();
  return g;
}

double max_real_eig(const Mat& A) {
  return Eigen::EigenSolver<Mat>(A).eigenvalues().real().maxCoeff();
}

// Solves Acl' P + P Acl + W = 0 (Kronecker form, long double, full-pivot LU).
LMat lyapunov(const Mat& Acl, const Mat& W) {
  const Eigen::Index m = Acl.rows();
  const LMat a = Acl.cast<long double>();
  const LMat I = LMat::Identity(m, m);
  LMat L = LMat::Zero(m * m, m * m);
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j < m; ++j) {
      // vec(A' P) = (I kron A') vec P, vec(P A) = (A' kron I) vec P (column-major vec).
      if (i == j) L.block(i * m, j * m, m, m) += a.transpose();
      L.block(i * m, j * m, m, m) += a(j, i) * I;
    }
  const LMat w = -W.cast<long double>();
  const LVec p = L.fullPivLu().solve(Eigen::Map<const LVec>(w.data(), m * m));
  LMat P = Eigen::Map<const LMat>(p.data(), m, m);
  return (P + P.transpose()) / 2;
}

// One player's optimality: A_cl Hurwitz, P from the Lyapunov equation with weight W, and
// R K = B' P (relative error). Returns that relative error.
double optimality_error(const Mat& Acl, const Mat& W, const Mat& R, const Mat& B, const Mat& K) {
  const LMat P = lyapunov(Acl, W);
  const LMat lhs = R.cast<long double>() * K.cast<long double>();
  const LMat rhs = B.cast<long double>().transpose() * P;
  const long double scale = lhs.norm() + rhs.norm();
  if (scale == 0) return 0;
  return static_cast<double>((lhs - rhs).norm() / scale);
}

// Relative CARE residual of the P solving the Lyapunov equation of the reported gain:
// ||A'P + P A - P B R^-1 B' P + Q|| over the sum of the terms' norms (CGT joint, LQR each).
double care_residual(const Mat& A, const Mat& B, const Mat& Q, const Mat& R, const Mat& K) {
  const LMat P = lyapunov(A - B * K, Q + K.transpose() * R * K);
  const LMat a = A.cast<long double>(), b = B.cast<long double>(), q = Q.cast<long double>();
  const LMat G = b * R.cast<long double>().inverse() * b.transpose();
  const LMat t1 = a.transpose() * P, t2 = P * a, t3 = P * G * P;
  const long double scale = t1.norm() + t2.norm() + t3.norm() + q.norm();
  if (scale == 0) return 0;
  return static_cast<double>((t1 + t2 - t3 + q).norm() / scale);
}

// The gains of `summary` solve `g`'s game: a list of failures ("" when none).
std::string verify_gains(const Game& g, const nlohmann::json& controller) {
  std::ostringstream bad;
  const Mat Kh = json_matrix(controller["K_h"]), Kr = json_matrix(controller["K_r"]);
  const double a = g.alpha;
  const Mat Qh = a * g.Qhh + (1 - a) * g.Qrh, Qr = a * g.Qhr + (1 - a) * g.Qrr;
  const Mat Acl = g.A - g.B * Kh - g.B * Kr;
  constexpr double kTol = 1e-6;
  if (!Kh.allFinite() || !Kr.allFinite()) return "non-finite gains";
  if (g.type == "cgt") {
    if (!(max_real_eig(Acl) < 0)) bad << "closed loop not Hurwitz; ";
    Mat B(g.B.rows(), 2 * g.B.cols());
    B << g.B, g.B;
    Mat K(2 * Kh.rows(), Kh.cols());
    K << Kh, Kr;
    const int n = static_cast<int>(Kh.rows());
    Mat R = Mat::Zero(2 * n, 2 * n);
    R.topLeftCorner(n, n) = a * g.Rh;
    R.bottomRightCorner(n, n) = (1 - a) * g.Rr;
    const Mat Qgt = Qh + Qr;
    const double e = optimality_error(Acl, Qgt + K.transpose() * R * K, R, B, K);
    if (!(e < kTol)) bad << "joint gain not optimal (relative error " << e << "); ";
    const double res = care_residual(g.A, B, Qgt, R, K);
    if (!(res < kTol)) bad << "joint CARE residual " << res << "; ";
    // z_ref: Q_gt z_ref = Q_h ref_h + Q_r ref_r (the right side is in the range of Q_gt).
    const Vec z_ref = [&] {
      Vec v(controller["z_ref"].size());
      for (size_t i = 0; i < controller["z_ref"].size(); ++i)
        v(i) = controller["z_ref"][i].get<double>();
      return v;
    }();
    const Vec rhs = Qh * g.ref_h + Qr * g.ref_r;
    const double zr = (Qgt * z_ref - rhs).norm() / std::max(rhs.norm(), 1e-300);
    if (rhs.norm() > 0 && !(zr < kTol)) bad << "z_ref residual " << zr << "; ";
  } else if (g.type == "lqr") {
    const Mat Ah = g.A - g.B * Kh, Ar = g.A - g.B * Kr;
    if (!(max_real_eig(Ah) < 0)) bad << "human LQR loop not Hurwitz; ";
    if (!(max_real_eig(Ar) < 0)) bad << "robot LQR loop not Hurwitz; ";
    const double eh = optimality_error(Ah, Qh + Kh.transpose() * g.Rh * Kh, g.Rh, g.B, Kh);
    const double er = optimality_error(Ar, Qr + Kr.transpose() * g.Rr * Kr, g.Rr, g.B, Kr);
    if (!(eh < kTol)) bad << "human LQR gain not optimal (" << eh << "); ";
    if (!(er < kTol)) bad << "robot LQR gain not optimal (" << er << "); ";
    const double rh = care_residual(g.A, g.B, Qh, g.Rh, Kh),
                 rr = care_residual(g.A, g.B, Qr, g.Rr, Kr);
    if (!(rh < kTol)) bad << "human CARE residual " << rh << "; ";
    if (!(rr < kTol)) bad << "robot CARE residual " << rr << "; ";
  } else {  // ncgt: each gain the best response to the other on the joint closed loop
    if (!(max_real_eig(Acl) < 0)) bad << "Nash closed loop not Hurwitz; ";
    const Mat Wh = Qh + Kh.transpose() * g.Rh * Kh + Kr.transpose() * g.Rhr * Kr;
    const Mat Wr = Qr + Kr.transpose() * g.Rr * Kr + Kh.transpose() * g.Rrh * Kh;
    const double eh = optimality_error(Acl, Wh, g.Rh, g.B, Kh);
    const double er = optimality_error(Acl, Wr, g.Rr, g.B, Kr);
    if (!(eh < kTol)) bad << "human Nash gain not a best response (" << eh << "); ";
    if (!(er < kTol)) bad << "robot Nash gain not a best response (" << er << "); ";
  }
  // The reported closed-loop eigenvalues are those of A - B_h K_h - B_r K_r.
  const auto eig = Eigen::EigenSolver<Mat>(Acl).eigenvalues();
  const auto& reported = controller["eig_closed_loop"];
  if (reported.size() != static_cast<size_t>(eig.size())) bad << "eigenvalue count; ";
  double max_re = -1e300;
  for (const auto& e : reported) max_re = std::max(max_re, e[0].get<double>());
  if (std::abs(max_re - eig.real().maxCoeff()) > 1e-6 * std::max(1.0, eig.cwiseAbs().maxCoeff()))
    bad << "reported eigenvalues differ (max real part " << max_re << " vs "
        << eig.real().maxCoeff() << "); ";
  return bad.str();
}

class StressCase : public ::testing::TestWithParam<std::string> {};

TEST_P(StressCase, SolvedAndVerifiedOrRefusedWithAReason) {
  const fs::path file = fs::path(STRESS_CASES_DIR) / (GetParam() + ".yaml");
  const std::string text = slurp(file);
  const std::string first = text.substr(0, text.find('\n'));
  ASSERT_EQ(first.rfind("# expect: ", 0), 0u) << "first line must say '# expect: ...'";
  const std::string expect = first.substr(10);
  ASSERT_TRUE(expect == "ok" || expect == "refused" || expect == "either") << expect;

  const fs::path out = fs::temp_directory_path() /
                       ("phrisim_stress_" + std::to_string(::getpid()) + "_" + GetParam());
  fs::remove_all(out);
  const fs::path err = out.string() + ".err";
  const std::string cmd = "CI=1 '" PHRISIM_BIN "' run '" + file.string() + "' -o '" + out.string() +
                          "' >/dev/null 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  const int code = WEXITSTATUS(status);
  const std::string stderr_text = slurp(err);
  fs::remove(err);
  ASSERT_TRUE(code == 0 || code == 1) << "exit " << code << ": " << stderr_text;
  ASSERT_TRUE(fs::exists(out / "summary.json")) << stderr_text;
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));

  if (code == 0) {
    EXPECT_NE(expect, "refused") << "solved a case that has no admissible solution";
    EXPECT_EQ(summary["status"], "ok");
    const YAML::Node sc = YAML::LoadFile((out / "scenario.resolved.yaml").string());
    const std::string problems = verify_gains(game_from(sc), summary["controller"]);
    EXPECT_EQ(problems, "") << "status ok with gains that do not solve the game";
  } else {
    EXPECT_NE(expect, "ok") << "refused a solvable case: " << stderr_text;
    EXPECT_EQ(summary["status"], "failed");
    ASSERT_TRUE(summary.contains("reason"));
    EXPECT_GT(summary["reason"].get<std::string>().size(), 10u);
    EXPECT_NE(stderr_text.find("run failed"), std::string::npos) << stderr_text;
    EXPECT_FALSE(summary.contains("controller") && summary["controller"].contains("K_h"))
        << "a refused case must not report gains";
  }
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Cases, StressCase, ::testing::ValuesIn(case_names()),
                         [](const auto& info) { return info.param; });

// The verifier itself must reject wrong gains (else the corpus could not fail): the paper's
// CGT gains, perturbed by 1 %, fail the optimality check.
TEST(StressVerifier, RejectsPerturbedGains) {
  const YAML::Node sc = YAML::Load(
      "plant: {M: [[10]], D: [[25]], K: [[0]]}\n"
      "task: {ref_h: [1, 0], ref_r: [0.5, 0]}\n"
      "weights: {Qhh: [[1, 0], [0, 1e-4]], Qhr: [[0, 0], [0, 0]], Qrh: [[0, 0], [0, 0]],\n"
      "          Qrr: [[1, 0], [0, 1e-4]], Rh: [[5e-4]], Rr: [[5e-4]], Rhr: [[0]], Rrh: [[0]]}\n"
      "controller: {type: cgt, alpha: 0.5}\n");
  const Game g = game_from(sc);
  // CGT here is the LQR of z' = A z + B (u_h + u_r) with R = blkdiag(aRh, (1-a)Rr): by symmetry
  // K_h = K_r = k, and the scalar reduction gives the closed form of the joint CARE. Solve it
  // by the Hamiltonian's stable eigenvectors (a second method) for the reference gains.
  Mat B(2, 2);
  B << g.B, g.B;
  const Mat R = (Eigen::Vector2d(0.5 * 5e-4, 0.5 * 5e-4)).asDiagonal();
  const Mat Q = 0.5 * (g.Qhh + g.Qrr);
  Mat H(4, 4);
  H << g.A, -B * R.inverse() * B.transpose(), -Q, -g.A.transpose();
  Eigen::EigenSolver<Mat> es(H);
  Eigen::MatrixXcd V(4, 2);
  int k = 0;
  for (int i = 0; i < 4; ++i)
    if (es.eigenvalues()(i).real() < 0) V.col(k++) = es.eigenvectors().col(i);
  ASSERT_EQ(k, 2);
  const Mat P = (V.bottomRows(2) * V.topRows(2).inverse()).real();
  const Mat K = R.inverse() * B.transpose() * P;
  auto as_json = [](const Mat& Kh, const Mat& Kr, const Mat& A, const Mat& Bm) {
    nlohmann::json c;
    c["K_h"] = {{Kh(0, 0), Kh(0, 1)}};
    c["K_r"] = {{Kr(0, 0), Kr(0, 1)}};
    const auto eig = Eigen::EigenSolver<Mat>(A - Bm * Kh - Bm * Kr).eigenvalues();
    c["eig_closed_loop"] = nlohmann::json::array();
    for (int i = 0; i < eig.size(); ++i)
      c["eig_closed_loop"].push_back({eig(i).real(), eig(i).imag()});
    c["z_ref"] = {0.75, 0.0};
    return c;
  };
  const Mat Kh = K.topRows(1), Kr = K.bottomRows(1);
  EXPECT_EQ(verify_gains(g, as_json(Kh, Kr, g.A, g.B)), "");
  EXPECT_NE(verify_gains(g, as_json(1.01 * Kh, Kr, g.A, g.B)), "");
}

}  // namespace
