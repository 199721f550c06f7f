#include "segue/weights/full_weights.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

namespace segue::weights {

namespace {

constexpr double kNormEpsilon2 = 1e-12; // ‖U‖_F is taken as √(‖U‖² + ε²): smooth at U = 0

double sigmoid(double x) noexcept {
   return 1.0 / (1.0 + std::exp(-x));
}

// tanh through the vectorised exp (Eigen has no vectorised double tanh): 1 − 2 / (1 + e^{2x}),
// which saturates to ±1 without overflow trouble (e^{2x} = ∞ gives 1). Absolute error ≈ 1e-16.
template <typename In, typename Out> void tanh_into(const In &x, Out &&y) noexcept {
   y.array() = 1.0 - 2.0 / (1.0 + (2.0 * x.array()).exp());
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

// X ← M⁻ᵀ X for a lower triangular M (back substitution on Mᵀ, column by column); small sizes.
void solve_lower_transposed_in_place(const Eigen::MatrixXd &M, Eigen::MatrixXd &X) noexcept {
   const int     n = int(M.rows());
   const double *m = M.data();
   for (int i = n - 1; i >= 0; --i) {
      const double  inv = 1.0 / m[i * n + i];
      const double *col = m + i * n; // column i of M: M(j, i) for j > i below the diagonal
      for (int c = 0; c < X.cols(); ++c) {
         double *x = X.data() + c * n;
         double  v = x[i];
         for (int j = i + 1; j < n; ++j)
            v -= col[j] * x[j];
         x[i] = v * inv;
      }
   }
}

// Per skill k ≥ 1: the z ranges of the earlier skills coupled to k, contiguous ones merged.
std::vector<std::vector<std::pair<int, int>>> coupled_ranges(const SkillBlocks &blocks,
                                                             Coupling           coupling) {
   std::vector<std::vector<std::pair<int, int>>> ranges(std::size_t(blocks.n_skills()));
   for (int k = 1; k < blocks.n_skills(); ++k) {
      auto &r = ranges[std::size_t(k)];
      for (int j = 0; j < k; ++j) {
         if (coupling == Coupling::groups && blocks.group[j] != blocks.group[k])
            continue;
         if (!r.empty() && r.back().first + r.back().second == blocks.z_offset[j])
            r.back().second += blocks.z_dim[j];
         else
            r.emplace_back(blocks.z_offset[j], blocks.z_dim[j]);
      }
   }
   return ranges;
}

} // namespace

const char *to_string(Coupling coupling) noexcept {
   return coupling == Coupling::groups ? "groups" : "all";
}

std::optional<Coupling> coupling_from_string(std::string_view name) noexcept {
   if (name == "all")
      return Coupling::all;
   if (name == "groups")
      return Coupling::groups;
   return std::nullopt;
}

// Per sample and skill k ≥ 1 (index k−1): U_k = tanh(head), K_k (the coupled rows only:
// n_coupled_k × d_k) and M_k = chol(I − K_kᵀK_k).
struct FullWeights::FullWorkspace final : WeightModel::Workspace {
   std::unique_ptr<DiagonalWeights::Pass>    diag_pass;
   Mlp::Cache                                off_cache;
   Eigen::MatrixXd                           input;    // 1 × capacity
   Eigen::MatrixXd                           tanh_out; // tanh of the offdiag outputs × capacity
   std::vector<Eigen::MatrixXd>              L;        // per sample, n_z × n_z
   std::vector<std::vector<Eigen::MatrixXd>> U, K, M;  // [sample][k−1]
   Eigen::MatrixXd                           v, unorm; // (K−1) × capacity
   // backward scratch
   Eigen::MatrixXd              Lbar, Gsym;    // n_z × n_z (dense dW only)
   std::vector<Eigen::MatrixXd> Kbar, Mbar, X; // per skill k ≥ 1
   Eigen::MatrixXd              dw;            // n_skills × capacity
   Eigen::MatrixXd              d_off;         // offdiag outputs × capacity
   Eigen::VectorXd              a, c;     // n_z: Lᵀ x (multiply), Lᵀ q and Lᵀ p (factored)
   Eigen::VectorXd              a_k, c_k; // a and c at skill k's coupled entries
};

int FullWeights::offdiag_output_size(const SkillBlocks &blocks, Coupling coupling) {
   const auto ranges = coupled_ranges(blocks, coupling);
   int        n = blocks.n_skills() - 1;
   for (int k = 1; k < blocks.n_skills(); ++k)
      for (const auto &[first, count] : ranges[std::size_t(k)])
         n += count * blocks.z_dim[k];
   return n;
}

namespace {

Mlp make_offdiag(const DiagonalWeights &diagonal, const FullOptions &options, std::uint64_t seed) {
   MlpArchitecture arch;
   arch.sizes = {1};
   arch.sizes.insert(arch.sizes.end(), options.hidden.begin(), options.hidden.end());
   arch.sizes.push_back(FullWeights::offdiag_output_size(diagonal.blocks(), options.coupling));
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
    : FullWeights(
          make_offdiag(diagonal, options, seed), diagonal, options.v_max, options.coupling) {}

FullWeights::FullWeights(Mlp offdiag, DiagonalWeights diagonal, double v_max, Coupling coupling)
    : WeightModel(diagonal.blocks()), diagonal_(std::move(diagonal)), offdiag_(std::move(offdiag)),
      v_max_(v_max), coupling_(coupling), coupled_(coupled_ranges(blocks_, coupling)) {
   if (n_skills() < 2)
      throw std::invalid_argument("a full weight model needs at least two skills");
   const int outputs = offdiag_output_size(blocks_, coupling_);
   if (offdiag_.n_inputs() != 1 || offdiag_.n_outputs() != outputs)
      throw std::invalid_argument(fmt::format(
          "offdiag network maps {} → {} values; expected 1 → {} ({} norms + U blocks) for this "
          "layout with coupling '{}'",
          offdiag_.n_inputs(), offdiag_.n_outputs(), outputs, n_skills() - 1,
          to_string(coupling_)));
   if (!(v_max_ > 0.0 && v_max_ < 1.0))
      throw std::invalid_argument(
          fmt::format("v_max = {}: must be in (0, 1) so that W stays positive definite", v_max_));
   u_offset_.assign(n_skills(), 0);
   n_coupled_.assign(n_skills(), 0);
   int off = n_skills() - 1;
   for (int k = 1; k < n_skills(); ++k) {
      for (const auto &[first, count] : coupled_[std::size_t(k)])
         n_coupled_[k] += count;
      u_offset_[k] = off;
      off += n_coupled_[k] * blocks_.z_dim[k];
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
   ws->tanh_out = Eigen::MatrixXd::Zero(offdiag_.n_outputs(), capacity);
   ws->dW_left = Eigen::MatrixXd::Zero(n, capacity);
   ws->dW_right = Eigen::MatrixXd::Zero(n, capacity);
   ws->a = Eigen::VectorXd::Zero(n);
   ws->c = Eigen::VectorXd::Zero(n);
   ws->a_k = Eigen::VectorXd::Zero(n);
   ws->c_k = Eigen::VectorXd::Zero(n);
   // L's zero pattern is fixed (the blocks forward_batch writes), so it is cleared once here.
   ws->L.assign(capacity, Eigen::MatrixXd::Zero(n, n));
   ws->U.resize(capacity);
   ws->K.resize(capacity);
   ws->M.resize(capacity);
   for (int b = 0; b < capacity; ++b)
      for (int k = 1; k < K; ++k) {
         const int r = n_coupled_[k], d = blocks_.z_dim[k];
         ws->U[b].push_back(Eigen::MatrixXd::Zero(r, d));
         ws->K[b].push_back(Eigen::MatrixXd::Zero(r, d));
         ws->M[b].push_back(Eigen::MatrixXd::Zero(d, d));
      }
   ws->v = Eigen::MatrixXd::Zero(K - 1, capacity);
   ws->unorm = Eigen::MatrixXd::Zero(K - 1, capacity);
   ws->Lbar = Eigen::MatrixXd::Zero(n, n);
   ws->Gsym = Eigen::MatrixXd::Zero(n, n);
   for (int k = 1; k < K; ++k) {
      const int r = n_coupled_[k], d = blocks_.z_dim[k];
      ws->Kbar.push_back(Eigen::MatrixXd::Zero(r, d));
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
   const auto  heads = ws.off_cache.output();
   const auto &w = diagonal_.pass_weights(*ws.diag_pass);
   const int   n_norms = K - 1, n_u = offdiag_.n_outputs() - n_norms;
   tanh_into(heads.bottomRows(n_u), ws.tanh_out.block(n_norms, 0, n_u, B)); // the U blocks
   using RowMajorMap =
       Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
   for (int b = 0; b < B; ++b) {
      auto     &L = ws.L[b];
      const int d0 = blocks_.z_dim[0];
      L.topLeftCorner(d0, d0).diagonal().setConstant(std::sqrt(w(0, b)));
      for (int k = 1; k < K; ++k) {
         const int    o = blocks_.z_offset[k], d = blocks_.z_dim[k];
         const double c = std::sqrt(w(k, b));
         auto        &U = ws.U[b][k - 1];
         auto        &Kk = ws.K[b][k - 1];
         auto        &M = ws.M[b][k - 1];
         U = RowMajorMap(ws.tanh_out.col(b).data() + u_offset_[k], n_coupled_[k], d);
         const double v = v_max_ * sigmoid(heads(k - 1, b));
         const double nrm = std::sqrt(U.squaredNorm() + kNormEpsilon2);
         ws.v(k - 1, b) = v;
         ws.unorm(k - 1, b) = nrm;
         Kk = (v / nrm) * U; // eq. (9): ‖K_k‖₂ ≤ ‖K_k‖_F ≤ v_k ≤ v_max < 1
         M.noalias() = -Kk.transpose().lazyProduct(Kk);
         M.diagonal().array() += 1.0;
         cholesky_in_place(M);
         // Row block k of L: √w_k K_kᵀ on the coupled columns, √w_k M on its own.
         int row = 0;
         for (const auto &[first, count] : coupled_[std::size_t(k)]) {
            L.block(o, first, d, count) = c * Kk.middleRows(row, count).transpose();
            row += count;
         }
         L.block(o, o, d, d) = c * M;
      }
      if (!ws.factored) {
         ws.W[b].noalias() = L * L.transpose();
         // Exactly symmetric (the GEMM's round-off is not): mirror the lower triangle.
         ws.W[b].triangularView<Eigen::StrictlyUpper>() = ws.W[b].transpose();
      }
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
      // W = L Lᵀ ⇒ L̄ = (W̄ + W̄ᵀ) L; with W̄ = p qᵀ that is p aᵀ + q cᵀ, a = Lᵀq, c = Lᵀp, and
      // only the blocks of L that can be non-zero are formed.
      const auto p = ws.dW_left.col(b), q = ws.dW_right.col(b);
      if (ws.factored) {
         ws.a.noalias() = L.triangularView<Eigen::Lower>().transpose() * q;
         ws.c.noalias() = L.triangularView<Eigen::Lower>().transpose() * p;
      } else {
         ws.Gsym = ws.dW[b] + ws.dW[b].transpose();
         ws.Lbar.noalias() = ws.Gsym * L;
      }
      const int d0 = blocks_.z_dim[0];
      double    c0 = std::sqrt(w(0, b));
      ws.dw(0, b) = (ws.factored ? p.head(d0).dot(ws.a.head(d0)) + q.head(d0).dot(ws.c.head(d0))
                                 : ws.Lbar.topLeftCorner(d0, d0).trace()) /
                    (2.0 * c0);
      for (int k = 1; k < K; ++k) {
         const int    o = blocks_.z_offset[k], d = blocks_.z_dim[k], r = n_coupled_[k];
         const double c = std::sqrt(w(k, b));
         const auto  &U = ws.U[b][k - 1];
         const auto  &Kk = ws.K[b][k - 1];
         const auto  &M = ws.M[b][k - 1];
         auto        &Kbar = ws.Kbar[k - 1]; // first L̄'s coupled block transposed, then K̄
         auto        &Mbar = ws.Mbar[k - 1];
         auto        &X = ws.X[k - 1];
         if (ws.factored) {
            int row = 0;
            for (const auto &[first, count] : coupled_[std::size_t(k)]) {
               ws.a_k.segment(row, count) = ws.a.segment(first, count);
               ws.c_k.segment(row, count) = ws.c.segment(first, count);
               row += count;
            }
            Kbar.noalias() = ws.a_k.head(r) * p.segment(o, d).transpose();
            Kbar.noalias() += ws.c_k.head(r) * q.segment(o, d).transpose();
            Mbar.noalias() = p.segment(o, d) * ws.a.segment(o, d).transpose();
            Mbar.noalias() += q.segment(o, d) * ws.c.segment(o, d).transpose();
         } else {
            int row = 0;
            for (const auto &[first, count] : coupled_[std::size_t(k)]) {
               Kbar.middleRows(row, count) = ws.Lbar.block(o, first, d, count).transpose();
               row += count;
            }
            Mbar = ws.Lbar.block(o, o, d, d);
         }
         Mbar = Mbar.triangularView<Eigen::Lower>();
         // Row block k of L is [c Kᵀ, c M] (on the coupled columns).
         const double cbar = (Kbar.array() * Kk.array()).sum() + (Mbar.array() * M.array()).sum();
         ws.dw(k, b) = cbar / (2.0 * c);
         Kbar *= c;
         Mbar *= c;
         // Cholesky backward (M Mᵀ = S): S̄ = sym(M⁻ᵀ Φ(Mᵀ M̄) M⁻¹), Φ = lower triangle, half
         // diagonal.
         X.noalias() = M.transpose().lazyProduct(Mbar);
         X = X.triangularView<Eigen::Lower>();
         X.diagonal() *= 0.5;
         solve_lower_transposed_in_place(M, X);
         X.transposeInPlace();
         solve_lower_transposed_in_place(M, X);
         // X = Āᵀ; S = I − KᵀK ⇒ K̄ −= K (Ā + Āᵀ).
         Kbar.noalias() -= Kk.lazyProduct(X + X.transpose());
         // K = (v / n) U, n = √(‖U‖² + ε²).
         const double v = ws.v(k - 1, b), n = ws.unorm(k - 1, b);
         const double kbar_u = (Kbar.array() * U.array()).sum();
         const double vbar = kbar_u / n;
         const double sig = v / v_max_;
         ws.d_off(k - 1, b) = vbar * v_max_ * sig * (1.0 - sig);
         double *dh = &ws.d_off(u_offset_[k], b);
         for (int i = 0; i < r; ++i)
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

void FullWeights::batch_multiply(Workspace                               &base,
                                 int                                      b,
                                 const Eigen::Ref<const Eigen::VectorXd> &x,
                                 Eigen::Ref<Eigen::VectorXd>              y) const noexcept {
   auto       &ws = static_cast<FullWorkspace &>(base);
   const auto &L = ws.L[b];
   ws.a.noalias() = L.triangularView<Eigen::Lower>().transpose() * x;
   y.noalias() = L.triangularView<Eigen::Lower>() * ws.a;
}

void FullWeights::batch_skill_weights(const Workspace            &base,
                                      int                         b,
                                      Eigen::Ref<Eigen::VectorXd> w) const noexcept {
   w = diagonal_.pass_weights(*static_cast<const FullWorkspace &>(base).diag_pass).col(b);
}

nlohmann::json FullWeights::to_json() const {
   auto json = json_header();
   json["v_max"] = v_max_;
   json["coupling"] = to_string(coupling_);
   auto diag = diagonal_.to_json();
   json["diagonal"] = {{"logit_floor", diag["logit_floor"]}, {"network", diag["network"]}};
   json["offdiag"] = offdiag_.to_json();
   return json;
}

} // namespace segue::weights
