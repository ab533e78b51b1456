#include "t3tune/ident/variable_projection_cost.hpp"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>

#include "fls_jet_parameters.hpp"
#include "shape_jacobian_rows.hpp"

namespace t3tune {

// Per chunk of samples: its sparse regressor rows, its part of the normal equations, its scratch.
struct VariableProjectionCost::Chunk {
  Chunk(const FlsParameterVector& pv, ShapeDerivatives method)
      : arrays(pv), ws(pv.layout()), regressor(pv.layout()), shape_rows(pv, method) {}
  int begin = 0, end = 0;
  std::vector<int> row_start, index;  // sample s's nonzeros: index/value[row_start[s - begin] ...]
  std::vector<double> value;
  Eigen::MatrixXd normal, cross;      // Phi^T Phi (lower triangle) and Phi^T J_theta of the chunk
  Eigen::VectorXd rhs;                // Phi^T y
  // Consequent indices some sample of the chunk touches (sorted), and a mask of them. A chunk's samples are
  // contiguous in time, so they touch a fraction of the rules: the chunk's normal and cross entries outside
  // touched x touched stay exactly 0, and are neither cleared nor summed (adding +0.0 changes no bits).
  std::vector<int> touched;
  std::vector<char> is_touched;
  FlsArrays<double> arrays;
  FlsWorkspace<double> ws;
  FlsRegressor<double> regressor;
  internal::ShapeJacobianRows shape_rows;
};

struct VariableProjectionCost::State {
  std::vector<std::unique_ptr<Chunk>> chunks;
  Eigen::MatrixXd prior_normal;  // A^T A
  Eigen::LLT<Eigen::MatrixXd> llt;
  Eigen::VectorXd w;
  bool ok = false;
  std::vector<double> solved_shape;  // Ceres evaluates the Jacobian at the point whose residuals it just had
};

VariableProjectionCost::VariableProjectionCost(const FlsParameterVector* pv, const double* x, const double* y,
                                               int count, const LinearPrior* prior, int num_threads,
                                               ShapeDerivatives shape_derivatives)
    : pv_(pv), x_(x), y_(y), count_(count), prior_(prior), num_threads_(std::max(1, num_threads)),
      state_(std::make_unique<State>()) {
  const int p = pv->ConsequentSize();
  if (prior != nullptr) {
    for (double o : prior->origin) {
      if (o != 0.0) throw std::invalid_argument("VariableProjectionCost: the consequent prior must have origin 0");
    }
  }
  set_num_residuals(count + static_cast<int>(prior != nullptr ? prior->rows.size() : 0));
  mutable_parameter_block_sizes()->push_back(pv->ShapeSize());
  // A fixed number of chunks (bounded by the memory of their normal matrices): thread-count independent sums.
  const long budget = 20000000L / std::max<long>(1, static_cast<long>(p) * p);
  const int num_chunks = static_cast<int>(std::clamp<long>(budget, 1, 16));
  for (int c = 0; c < num_chunks; ++c) {
    auto chunk = std::make_unique<Chunk>(*pv, shape_derivatives);
    chunk->begin = static_cast<int>(static_cast<long>(count) * c / num_chunks);
    chunk->end = static_cast<int>(static_cast<long>(count) * (c + 1) / num_chunks);
    chunk->normal = Eigen::MatrixXd::Zero(p, p);
    chunk->cross = Eigen::MatrixXd::Zero(p, pv->ShapeSize());
    chunk->rhs.resize(p);
    chunk->is_touched.assign(static_cast<size_t>(p), 0);
    state_->chunks.push_back(std::move(chunk));
  }
  state_->prior_normal = Eigen::MatrixXd::Zero(p, p);
  Eigen::VectorXd unused = Eigen::VectorXd::Zero(p);
  if (prior_ != nullptr) prior_->AccumulateNormal(state_->prior_normal.data(), unused.data());
}

VariableProjectionCost::~VariableProjectionCost() = default;

bool VariableProjectionCost::Solve(const double* shape) const {
  State& st = *state_;
  if (!st.solved_shape.empty() && std::equal(st.solved_shape.begin(), st.solved_shape.end(), shape)) return st.ok;
  st.solved_shape.assign(shape, shape + pv_->ShapeSize());
  const int n = pv_->layout().NumInputs(), m = pv_->ConsequentsPerSide(), p = pv_->ConsequentSize();
  const bool tied = pv_->Tied();
  std::vector<double> zero(static_cast<size_t>(p), 0.0);
  const int num_chunks = static_cast<int>(st.chunks.size());
#pragma omp parallel for num_threads(num_threads_) schedule(dynamic, 1)
  for (int c = 0; c < num_chunks; ++c) {
    Chunk& ch = *st.chunks[static_cast<size_t>(c)];
    pv_->Map(shape, zero.data(), &ch.arrays);
    for (int j : ch.touched) {
      for (int i : ch.touched) ch.normal(i, j) = 0.0;
      ch.is_touched[static_cast<size_t>(j)] = 0;
    }
    ch.touched.clear();
    ch.rhs.setZero();
    ch.row_start.clear();
    ch.index.clear();
    ch.value.clear();
    for (int s = ch.begin; s < ch.end; ++s) {
      EvaluateFls(pv_->layout(), ch.arrays.View(), x_ + static_cast<size_t>(s) * n, &ch.ws, &ch.regressor);
      const int first = static_cast<int>(ch.index.size());
      ch.row_start.push_back(first);
      for (int l = 0; l < m; ++l) {
        const double u = ch.regressor.upper[static_cast<size_t>(l)], lo = ch.regressor.lower[static_cast<size_t>(l)];
        if (tied) {
          if (u + lo != 0.0) {
            ch.index.push_back(l);
            ch.value.push_back(u + lo);
          }
        } else {
          if (u != 0.0) {
            ch.index.push_back(l);
            ch.value.push_back(u);
          }
          if (lo != 0.0) {
            ch.index.push_back(m + l);
            ch.value.push_back(lo);
          }
        }
      }
      const int last = static_cast<int>(ch.index.size());
      for (int a = first; a < last; ++a) {
        const double va = ch.value[static_cast<size_t>(a)];
        const int ia = ch.index[static_cast<size_t>(a)];
        if (!ch.is_touched[static_cast<size_t>(ia)]) {
          ch.is_touched[static_cast<size_t>(ia)] = 1;
          ch.touched.push_back(ia);
        }
        ch.rhs[ia] += va * y_[s];
        // Lower triangle only (the Cholesky factorisation reads no more): entry (ia, ib) with ib <= ia.
        for (int b = first; b < last; ++b) {
          const int ib = ch.index[static_cast<size_t>(b)];
          if (ib <= ia) ch.normal(ia, ib) += va * ch.value[static_cast<size_t>(b)];
        }
      }
    }
    ch.row_start.push_back(static_cast<int>(ch.index.size()));
    std::sort(ch.touched.begin(), ch.touched.end());
  }
  // The chunks summed in a fixed order over their touched entries (each entry's additions in chunk order,
  // skipping only exact zeros): the same bits as summing the whole matrices, for any thread count.
  Eigen::MatrixXd normal = st.prior_normal;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(p);
  for (const auto& ch : st.chunks) {
    for (int j : ch->touched) {
      for (int i : ch->touched) {
        if (i >= j) normal(i, j) += ch->normal(i, j);
      }
    }
    rhs += ch->rhs;
  }
  for (int j = 1; j < p; ++j) {
    for (int i = 0; i < j; ++i) normal(i, j) = normal(j, i);
  }
  st.llt.compute(normal);
  st.ok = st.llt.info() == Eigen::Success;
  if (st.ok) {
    st.w = st.llt.solve(rhs);
    st.ok = st.w.allFinite();
  }
  return st.ok;
}

bool VariableProjectionCost::Consequents(const double* shape, double* consequents) const {
  if (!Solve(shape)) return false;
  std::copy(state_->w.data(), state_->w.data() + state_->w.size(), consequents);
  return true;
}

bool VariableProjectionCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const double* shape = parameters[0];
  if (!Solve(shape)) return false;
  State& st = *state_;
  const FlsLayout& layout = pv_->layout();
  const int n = layout.NumInputs(), ns = pv_->ShapeSize(), p = pv_->ConsequentSize();
  const double* w = st.w.data();
  double* jac = jacobians != nullptr ? jacobians[0] : nullptr;
  const int num_chunks = static_cast<int>(st.chunks.size());
#pragma omp parallel for num_threads(num_threads_) schedule(dynamic, 1)
  for (int c = 0; c < num_chunks; ++c) {
    Chunk& ch = *st.chunks[static_cast<size_t>(c)];
    if (jac != nullptr) {
      ch.shape_rows.SetParameters(shape, w);
      for (int i : ch.touched) ch.cross.row(i).setZero();
    }
    const FlsParameters<double> pd = ch.arrays.View();
    for (int s = ch.begin; s < ch.end; ++s) {
      const int first = ch.row_start[static_cast<size_t>(s - ch.begin)];
      const int last = ch.row_start[static_cast<size_t>(s - ch.begin + 1)];
      double yhat = 0.0;
      for (int a = first; a < last; ++a) yhat += ch.value[static_cast<size_t>(a)] * w[ch.index[static_cast<size_t>(a)]];
      residuals[s] = yhat - y_[s];
      if (jac == nullptr) continue;
      double* row = jac + static_cast<size_t>(s) * ns;
      std::fill(row, row + ns, 0.0);
      const double* xs = x_ + static_cast<size_t>(s) * n;
      const std::vector<int>& ids = ch.shape_rows.Compute(pd, xs, row);
      // Phi^T J_theta, only over this row's nonzero regressor entries and touched shape columns.
      for (int a = first; a < last; ++a) {
        const double v = ch.value[static_cast<size_t>(a)];
        const int ia = ch.index[static_cast<size_t>(a)];
        for (int id : ids) ch.cross(ia, id) += v * row[id];
      }
    }
  }
  // Prior rows: A w*.
  const int rows_prior = prior_ != nullptr ? static_cast<int>(prior_->rows.size()) : 0;
  for (int r = 0; r < rows_prior; ++r) {
    double v = 0.0;
    for (const auto& [j, a] : prior_->rows[static_cast<size_t>(r)].terms) v += a * w[j];
    residuals[count_ + r] = v;
  }
  if (jac == nullptr) return true;
  Eigen::MatrixXd cross = Eigen::MatrixXd::Zero(p, ns);
  for (const auto& ch : st.chunks) {
    for (int i : ch->touched) cross.row(i) += ch->cross.row(i);
  }
  const Eigen::MatrixXd g = st.llt.solve(cross);  // p x ns
#pragma omp parallel for num_threads(num_threads_) schedule(dynamic, 1)
  for (int c = 0; c < num_chunks; ++c) {
    const Chunk& ch = *st.chunks[static_cast<size_t>(c)];
    for (int s = ch.begin; s < ch.end; ++s) {
      double* row = jac + static_cast<size_t>(s) * ns;
      const int first = ch.row_start[static_cast<size_t>(s - ch.begin)];
      const int last = ch.row_start[static_cast<size_t>(s - ch.begin + 1)];
      for (int a = first; a < last; ++a) {
        const double v = ch.value[static_cast<size_t>(a)];
        const int ia = ch.index[static_cast<size_t>(a)];
        for (int k = 0; k < ns; ++k) row[k] -= v * g(ia, k);
      }
    }
  }
  for (int r = 0; r < rows_prior; ++r) {
    double* row = jac + static_cast<size_t>(count_ + r) * ns;
    std::fill(row, row + ns, 0.0);
    for (const auto& [j, a] : prior_->rows[static_cast<size_t>(r)].terms) {
      for (int k = 0; k < ns; ++k) row[k] -= a * g(j, k);
    }
  }
  return true;
}

}  // namespace t3tune
