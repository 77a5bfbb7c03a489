#pragma once
// Concrete Eigen types used across the library: no MatrixBase<Derived> templates.
#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace pr {

using Vec = Eigen::VectorXd;                       // dense column vector
using Mat = Eigen::MatrixXd;                       // dense, column-major
using SparseMatrix = Eigen::SparseMatrix<double>;  // column-major, int indices
using Triplet = Eigen::Triplet<double>;

}  // namespace pr
