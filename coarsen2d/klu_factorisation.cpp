#include "coarsen2d/klu_factorisation.hpp"

#include "common/error.hpp"

#include <klu.h>

#include <string>
#include <vector>

namespace nvs::coarsen2d {

namespace {

klu_common defaults() {
  klu_common common;
  if (!klu_defaults(&common)) throw SolverError("klu_defaults failed");
  return common;
}

std::string status_text(int status) {
  switch (status) {
    case KLU_SINGULAR: return "singular matrix";
    case KLU_OUT_OF_MEMORY: return "out of memory";
    case KLU_INVALID: return "invalid matrix";
    case KLU_TOO_LARGE: return "integer overflow";
    default: return "status " + std::to_string(status);
  }
}

}  // namespace

struct KluFactorisation::Analysis {
  std::vector<int> column_starts, rows;  // the pattern it was computed for (compressed columns)
  klu_symbolic* symbolic = nullptr;

  ~Analysis() {
    klu_common common = defaults();
    klu_free_symbolic(&symbolic, &common);
  }
  bool matches(const Eigen::SparseMatrix<double>& m) const {
    const auto n = static_cast<std::size_t>(m.cols());
    if (column_starts.size() != n + 1 || rows.size() != static_cast<std::size_t>(m.nonZeros())) return false;
    for (std::size_t j = 0; j <= n; ++j) {
      if (column_starts[j] != m.outerIndexPtr()[j]) return false;
    }
    for (std::size_t k = 0; k < rows.size(); ++k) {
      if (rows[k] != m.innerIndexPtr()[k]) return false;
    }
    return true;
  }
};

struct KluFactorisation::Numeric {
  klu_common common = defaults();
  klu_numeric* factors = nullptr;

  ~Numeric() { klu_free_numeric(&factors, &common); }
};

KluFactorisation::KluFactorisation(const Eigen::SparseMatrix<double>& matrix) : numeric_(std::make_unique<Numeric>()) {
  if (!matrix.isCompressed()) throw SolverError("KluFactorisation: the matrix must be compressed");
  static thread_local std::shared_ptr<const Analysis> last;
  if (!last || !last->matches(matrix)) {
    auto analysis = std::make_shared<Analysis>();
    const int n = static_cast<int>(matrix.cols());
    analysis->column_starts.assign(matrix.outerIndexPtr(), matrix.outerIndexPtr() + n + 1);
    analysis->rows.assign(matrix.innerIndexPtr(), matrix.innerIndexPtr() + matrix.nonZeros());
    analysis->symbolic = klu_analyze(n, analysis->column_starts.data(), analysis->rows.data(), &numeric_->common);
    if (!analysis->symbolic) throw SolverError("KLU could not analyse the Jacobian dM/dh (" + status_text(numeric_->common.status) + ")");
    last = std::move(analysis);
  }
  analysis_ = last;
  auto& a = const_cast<Analysis&>(*analysis_);
  numeric_->factors = klu_factor(a.column_starts.data(), a.rows.data(), const_cast<double*>(matrix.valuePtr()), a.symbolic,
                                 &numeric_->common);
  if (!numeric_->factors || numeric_->common.status != KLU_OK) {
    throw SolverError("KLU could not factorise the Jacobian dM/dh (" + status_text(numeric_->common.status) + ")");
  }
}

KluFactorisation::~KluFactorisation() = default;

Eigen::VectorXd KluFactorisation::solve(const Eigen::VectorXd& rhs) const {
  Eigen::VectorXd x = rhs;
  auto& a = const_cast<Analysis&>(*analysis_);
  if (!klu_solve(a.symbolic, numeric_->factors, static_cast<int>(x.size()), 1, x.data(), &numeric_->common)) {
    throw SolverError("KLU solve failed (" + status_text(numeric_->common.status) + ")");
  }
  return x;
}

}  // namespace nvs::coarsen2d
