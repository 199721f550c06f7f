#include "segue/weights/full_weights.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>

namespace segue::weights {

namespace {

constexpr double kNormEpsilon2 = 1e-12; // ‖U‖_F is taken as √(‖U‖² + ε²): smooth at U = 0

double sigmoid(double x) noexcept {
   return 1.0 / (1.0 + std::exp(-x));
}

// In-place lower Cholesky factor of a small SPD matrix (upper triangle set to zero).
void cholesky_in_place(Eigen::Ref<Eigen::MatrixXd> A) noexcept {
   const int n = int(A.rows());
   for (int j = 0; j < n; ++j) {
      double d = A(j, j);
      for (int k = 0; k < j; ++k)
         d -= A(j, k) * A(j, k);
      const double ljj = std::sqrt(std::max(d, 1e-300));
      A(j, j) = ljj;
      for (int i = j + 1; i < n; ++i) {
         double v = A(i, j);
         for (int k = 0; k < j; ++k)
            v -= A(i, k) * A(j, k);
         A(i, j) = v / ljj;
      }
      for (int i = 0; i < j; ++i)
         A(i, j) = 0.0;
   }
}

} // namespace

// Per sample and skill k ≥ 1 (index k−1): U_k = tanh(head) (o_k × d_k), K_k, M_k = chol(I − KᵀK).
struct FullWeights::FullWorkspace final : WeightModel::Workspace {
   std::unique_ptr<DiagonalWeights::Pass>    diag_pass;
   Mlp::Cache                                off_cache;
   Eigen::MatrixXd                           input;    // 1 × capacity
   std::vector<Eigen::MatrixXd>              L;        // per sample, n_z × n_z
   std::vector<std::vector<Eigen::MatrixXd>> U, K, M;  // [sample][k−1]
   Eigen::MatrixXd                           v, unorm; // (K−1) × capacity
   // backward scratch
   Eigen::MatrixXd              Lbar, Gsym;    // n_z × n_z
   std::vector<Eigen::MatrixXd> Kbar, Mbar, X; // per skill k ≥ 1
   Eigen::MatrixXd              dw;            // n_skills × capacity
   Eigen::MatrixXd              d_off;         // offdiag outputs × capacity
};

int FullWeights::offdiag_output_size(const SkillBlocks &blocks) noexcept {
   int n = blocks.n_skills() - 1;
   for (int k = 1; k < blocks.n_skills(); ++k)
      n += blocks.z_offset[k] * blocks.z_dim[k];
   return n;
}

namespace {

Mlp make_offdiag(const DiagonalWeights &diagonal, const FullOptions &options, std::uint64_t seed) {
   MlpArchitecture arch;
   arch.sizes = {1};
   arch.sizes.insert(arch.sizes.end(), options.hidden.begin(), options.hidden.end());
   arch.sizes.push_back(FullWeights::offdiag_output_size(diagonal.blocks()));
   arch.activation = options.activation;
   arch.negative_slope = options.negative_slope;
   Mlp    mlp(arch);
   Random random(seed);
   mlp.initialize(random);
   // Start close to the diagonal model: small last layer, small norms (FullOptions).
   const int last = mlp.n_layers() - 1, in = arch.sizes[last], out = arch.sizes.back();
   int       offset = 0;
   for (int l = 0; l < last; ++l)
      offset += arch.sizes[l + 1] * arch.sizes[l] + arch.sizes[l + 1];
   auto &p = mlp.parameters();
   p.segment(offset, out * in + out) *= options.output_scale;
   const int n_norms = diagonal.n_skills() - 1;
   for (int i = 0; i < n_norms; ++i)
      p[offset + out * in + i] += options.norm_bias;
   return mlp;
}

} // namespace

FullWeights::FullWeights(const DiagonalWeights &diagonal,
                         const FullOptions     &options,
                         std::uint64_t          seed)
    : FullWeights(make_offdiag(diagonal, options, seed), diagonal, options.v_max) {}

FullWeights::FullWeights(Mlp offdiag, DiagonalWeights diagonal, double v_max)
    : WeightModel(diagonal.blocks()), diagonal_(std::move(diagonal)), offdiag_(std::move(offdiag)),
      v_max_(v_max) {
   if (n_skills() < 2)
      throw std::invalid_argument("a full weight model needs at least two skills");
   if (offdiag_.n_inputs() != 1 || offdiag_.n_outputs() != offdiag_output_size(blocks_))
      throw std::invalid_argument(fmt::format(
          "offdiag network maps {} → {} values; expected 1 → {} ({} norms + U blocks) for this "
          "layout",
          offdiag_.n_inputs(), offdiag_.n_outputs(), offdiag_output_size(blocks_), n_skills() - 1));
   if (!(v_max_ > 0.0 && v_max_ < 1.0))
      throw std::invalid_argument(
          fmt::format("v_max = {}: must be in (0, 1) so that W stays positive definite", v_max_));
   u_offset_.assign(n_skills(), 0);
   int off = n_skills() - 1;
   for (int k = 1; k < n_skills(); ++k) {
      u_offset_[k] = off;
      off += blocks_.z_offset[k] * blocks_.z_dim[k];
   }
}

std::unique_ptr<WeightModel> FullWeights::clone() const {
   return std::make_unique<FullWeights>(*this);
}

int FullWeights::n_parameters() const noexcept {
   return diagonal_.n_parameters() + offdiag_.n_parameters();
}

void FullWeights::get_parameters(Eigen::Ref<Eigen::VectorXd> theta) const noexcept {
   const int nd = diagonal_.n_parameters();
   diagonal_.get_parameters(theta.head(nd));
   theta.tail(offdiag_.n_parameters()) = offdiag_.parameters();
}

void FullWeights::set_parameters(const Eigen::Ref<const Eigen::VectorXd> &theta) noexcept {
   const int nd = diagonal_.n_parameters();
   diagonal_.set_parameters(theta.head(nd));
   offdiag_.parameters() = theta.tail(offdiag_.n_parameters());
}

std::unique_ptr<WeightModel::Workspace> FullWeights::make_workspace(int capacity) const {
   auto      ws = std::make_unique<FullWorkspace>();
   const int n = n_z(), K = n_skills();
   ws->capacity = capacity;
   ws->w_diag = Eigen::MatrixXd::Zero(n, capacity);
   ws->dw_diag = Eigen::MatrixXd::Zero(n, capacity);
   ws->W.assign(capacity, Eigen::MatrixXd::Zero(n, n));
   ws->dW.assign(capacity, Eigen::MatrixXd::Zero(n, n));
   ws->diag_pass = diagonal_.make_pass(capacity);
   ws->off_cache = offdiag_.make_cache(capacity);
   ws->input = Eigen::MatrixXd::Zero(1, capacity);
   ws->L.assign(capacity, Eigen::MatrixXd::Zero(n, n));
   ws->U.resize(capacity);
   ws->K.resize(capacity);
   ws->M.resize(capacity);
   for (int b = 0; b < capacity; ++b)
      for (int k = 1; k < K; ++k) {
         const int o = blocks_.z_offset[k], d = blocks_.z_dim[k];
         ws->U[b].push_back(Eigen::MatrixXd::Zero(o, d));
         ws->K[b].push_back(Eigen::MatrixXd::Zero(o, d));
         ws->M[b].push_back(Eigen::MatrixXd::Zero(d, d));
      }
   ws->v = Eigen::MatrixXd::Zero(K - 1, capacity);
   ws->unorm = Eigen::MatrixXd::Zero(K - 1, capacity);
   ws->Lbar = Eigen::MatrixXd::Zero(n, n);
   ws->Gsym = Eigen::MatrixXd::Zero(n, n);
   for (int k = 1; k < K; ++k) {
      const int o = blocks_.z_offset[k], d = blocks_.z_dim[k];
      ws->Kbar.push_back(Eigen::MatrixXd::Zero(o, d));
      ws->Mbar.push_back(Eigen::MatrixXd::Zero(d, d));
      ws->X.push_back(Eigen::MatrixXd::Zero(d, d));
   }
   ws->dw = Eigen::MatrixXd::Zero(K, capacity);
   ws->d_off = Eigen::MatrixXd::Zero(offdiag_.n_outputs(), capacity);
   return ws;
}

void FullWeights::forward_batch(std::span<const double> phases, Workspace &base) const noexcept {
   auto     &ws = static_cast<FullWorkspace &>(base);
   const int B = int(phases.size()), K = n_skills();
   ws.batch = B;
   diagonal_.forward_pass(phases, *ws.diag_pass);
   for (int b = 0; b < B; ++b)
      ws.input(0, b) = phases[b];
   offdiag_.forward(ws.input.leftCols(B), ws.off_cache);
   const auto  heads = ws.off_cache.output(); // U blocks read through post.back() (contiguous)
   const auto &w = diagonal_.pass_weights(*ws.diag_pass);
   using RowMajorMap =
       Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
   for (int b = 0; b < B; ++b) {
      auto &L = ws.L[b];
      L.setZero();
      const int d0 = blocks_.z_dim[0];
      L.topLeftCorner(d0, d0).diagonal().setConstant(std::sqrt(w(0, b)));
      for (int k = 1; k < K; ++k) {
         const int    o = blocks_.z_offset[k], d = blocks_.z_dim[k];
         const double c = std::sqrt(w(k, b));
         auto        &U = ws.U[b][k - 1];
         auto        &Kk = ws.K[b][k - 1];
         auto        &M = ws.M[b][k - 1];
         U = RowMajorMap(ws.off_cache.post.back().col(b).data() + u_offset_[k], o, d)
                 .array()
                 .tanh()
                 .matrix();
         const double v = v_max_ * sigmoid(heads(k - 1, b));
         const double nrm = std::sqrt(U.squaredNorm() + kNormEpsilon2);
         ws.v(k - 1, b) = v;
         ws.unorm(k - 1, b) = nrm;
         Kk = (v / nrm) * U; // eq. (9): ‖K_k‖₂ ≤ ‖K_k‖_F ≤ v_k ≤ v_max < 1
         M.noalias() = -Kk.transpose() * Kk;
         M.diagonal().array() += 1.0;
         cholesky_in_place(M);
         L.block(o, 0, d, o) = c * Kk.transpose();
         L.block(o, o, d, d) = c * M;
      }
      ws.W[b].noalias() = L * L.transpose();
      // Exactly symmetric (the GEMM's round-off is not): mirror the lower triangle.
      ws.W[b].triangularView<Eigen::StrictlyUpper>() = ws.W[b].transpose();
      for (int k = 0; k < K; ++k)
         ws.w_diag.col(b).segment(blocks_.z_offset[k], blocks_.z_dim[k]).setConstant(w(k, b));
   }
}

void FullWeights::backward_batch(Workspace &base, Eigen::Ref<Eigen::VectorXd> grad) const noexcept {
   auto       &ws = static_cast<FullWorkspace &>(base);
   const int   B = ws.batch, K = n_skills();
   const auto &w = diagonal_.pass_weights(*ws.diag_pass);
   for (int b = 0; b < B; ++b) {
      const auto &L = ws.L[b];
      // W = L Lᵀ  ⇒  L̄ = (W̄ + W̄ᵀ) L.
      ws.Gsym = ws.dW[b] + ws.dW[b].transpose();
      ws.Lbar.noalias() = ws.Gsym * L;
      const int d0 = blocks_.z_dim[0];
      double    c0 = std::sqrt(w(0, b));
      ws.dw(0, b) = ws.Lbar.topLeftCorner(d0, d0).trace() / (2.0 * c0);
      for (int k = 1; k < K; ++k) {
         const int    o = blocks_.z_offset[k], d = blocks_.z_dim[k];
         const double c = std::sqrt(w(k, b));
         const auto  &U = ws.U[b][k - 1];
         const auto  &Kk = ws.K[b][k - 1];
         const auto  &M = ws.M[b][k - 1];
         auto        &Kbar = ws.Kbar[k - 1];
         auto        &Mbar = ws.Mbar[k - 1];
         auto        &X = ws.X[k - 1];
         const auto   Bbar = ws.Lbar.block(o, 0, d, o);
         Mbar = ws.Lbar.block(o, o, d, d).triangularView<Eigen::Lower>();
         // Row block k of L is [c Kᵀ, c M].
         const double cbar =
             (Bbar.array() * Kk.transpose().array()).sum() + (Mbar.array() * M.array()).sum();
         ws.dw(k, b) = cbar / (2.0 * c);
         Kbar = c * Bbar.transpose();
         Mbar *= c;
         // Cholesky backward (M Mᵀ = S): S̄ = sym(M⁻ᵀ Φ(Mᵀ M̄) M⁻¹), Φ = lower triangle, half
         // diagonal.
         X.noalias() = M.transpose() * Mbar;
         X = X.triangularView<Eigen::Lower>();
         X.diagonal() *= 0.5;
         M.triangularView<Eigen::Lower>().transpose().solveInPlace(X);
         X.transposeInPlace();
         M.triangularView<Eigen::Lower>().transpose().solveInPlace(X);
         // X = Āᵀ; S = I − KᵀK ⇒ K̄ −= K (Ā + Āᵀ).
         Kbar.noalias() -= Kk * (X + X.transpose());
         // K = (v / n) U, n = √(‖U‖² + ε²).
         const double v = ws.v(k - 1, b), n = ws.unorm(k - 1, b);
         const double kbar_u = (Kbar.array() * U.array()).sum();
         const double vbar = kbar_u / n;
         const double sig = v / v_max_;
         ws.d_off(k - 1, b) = vbar * v_max_ * sig * (1.0 - sig);
         double *dh = &ws.d_off(u_offset_[k], b);
         for (int i = 0; i < o; ++i)
            for (int j = 0; j < d; ++j) {
               const double ubar = (v / n) * Kbar(i, j) - v * kbar_u / (n * n * n) * U(i, j);
               dh[i * d + j] = ubar * (1.0 - U(i, j) * U(i, j));
            }
      }
   }
   const int nd = diagonal_.n_parameters();
   diagonal_.backward_pass(ws.dw.leftCols(B), *ws.diag_pass, grad.head(nd));
   offdiag_.backward(ws.d_off.leftCols(B), ws.off_cache, grad.tail(offdiag_.n_parameters()));
}

void FullWeights::batch_skill_weights(const Workspace            &base,
                                      int                         b,
                                      Eigen::Ref<Eigen::VectorXd> w) const noexcept {
   w = diagonal_.pass_weights(*static_cast<const FullWorkspace &>(base).diag_pass).col(b);
}

nlohmann::json FullWeights::to_json() const {
   auto json = json_header();
   json["v_max"] = v_max_;
   auto diag = diagonal_.to_json();
   json["diagonal"] = {{"logit_floor", diag["logit_floor"]}, {"network", diag["network"]}};
   json["offdiag"] = offdiag_.to_json();
   return json;
}

} // namespace segue::weights
