#include "gbt/model/LinearSystem.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <stdexcept>
#include <string>

namespace gbt::model
{
namespace
{
void requireShape(const Eigen::MatrixXd &M, Eigen::Index rows, Eigen::Index cols, const char *name)
{
    if (M.rows() != rows || M.cols() != cols)
        throw std::invalid_argument(std::string(name) + " must be " + std::to_string(rows) + "x" +
                                    std::to_string(cols) + ", got " + std::to_string(M.rows()) + "x" +
                                    std::to_string(M.cols()));
    if (!M.allFinite())
        throw std::invalid_argument(std::string(name) + " has a non-finite entry");
}
} // namespace

bool isSymmetricPositiveDefinite(const Eigen::MatrixXd &M)
{
    if (M.rows() != M.cols() || M.rows() == 0 || !M.allFinite())
        return false;
    const double scale = std::max(1.0, M.cwiseAbs().maxCoeff());
    if ((M - M.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
        return false;
    Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (M + M.transpose()));
    if (llt.info() != Eigen::Success)
        return false;
    // Reject matrices that are numerically singular as well.
    const Eigen::VectorXd diag = llt.matrixL().toDenseMatrix().diagonal();
    return diag.minCoeff() > 1e-12 * std::sqrt(scale);
}

double LinearSystem::closedLoopSpectralRadius() const
{
    const Eigen::MatrixXd F = A - B * K;
    return F.eigenvalues().cwiseAbs().maxCoeff();
}

void LinearSystem::validate() const
{
    const auto n = A.rows();
    if (n == 0)
        throw std::invalid_argument("A is empty");
    requireShape(A, n, n, "A");
    if (B.cols() == 0)
        throw std::invalid_argument("B has no columns");
    requireShape(B, n, B.cols(), "B");
    if (C.rows() == 0)
        throw std::invalid_argument("C has no rows");
    requireShape(C, C.rows(), n, "C");
    requireShape(Q, n, n, "Q");
    requireShape(K, B.cols(), n, "K");
    if (!isSymmetricPositiveDefinite(Q))
        throw std::invalid_argument("Q (process noise) is not symmetric positive definite");
    if (!(dt > 0.0) || !std::isfinite(dt))
        throw std::invalid_argument("dt must be a positive finite number");
    if (workspaceDim < 2 || workspaceDim > 3 || workspaceDim > n)
        throw std::invalid_argument("workspace dimension must be 2 or 3 and at most the state dimension");
    const double rho = closedLoopSpectralRadius();
    if (!(rho < 1.0))
        throw std::invalid_argument("closed loop A - B K is not stable (spectral radius " + std::to_string(rho) +
                                    "); for the single integrator k * dt must lie in (0, 2)");
}

LinearSystem singleIntegrator(unsigned d, double dt, const Eigen::MatrixXd &Q, const Eigen::MatrixXd &K)
{
    LinearSystem s;
    s.model = "single_integrator";
    s.workspaceDim = d;
    s.dt = dt;
    s.A = Eigen::MatrixXd::Identity(d, d);
    s.B = dt * Eigen::MatrixXd::Identity(d, d);
    s.C = Eigen::MatrixXd::Identity(d, d);
    s.Q = Q;
    s.K = K;
    return s;
}

LinearSystem doubleIntegrator(unsigned d, double dt, const Eigen::MatrixXd &Q, const Eigen::MatrixXd &stateWeight,
                              const Eigen::MatrixXd &controlWeight)
{
    LinearSystem s;
    s.model = "double_integrator";
    s.workspaceDim = d;
    s.dt = dt;
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(d, d);
    s.A = Eigen::MatrixXd::Identity(2 * d, 2 * d);
    s.A.topRightCorner(d, d) = dt * I;
    s.B = Eigen::MatrixXd::Zero(2 * d, d);
    s.B.topRows(d) = 0.5 * dt * dt * I;
    s.B.bottomRows(d) = dt * I;
    s.C = Eigen::MatrixXd::Zero(d, 2 * d);
    s.C.leftCols(d) = I;
    s.Q = Q;
    requireShape(stateWeight, 2 * d, 2 * d, "LQR state weight");
    requireShape(controlWeight, d, d, "LQR control weight");
    s.K = dlqr(s.A, s.B, stateWeight, controlWeight);
    return s;
}

Eigen::MatrixXd dlqr(const Eigen::MatrixXd &A, const Eigen::MatrixXd &B, const Eigen::MatrixXd &Qw,
                     const Eigen::MatrixXd &Rw)
{
    if (!isSymmetricPositiveDefinite(Rw))
        throw std::invalid_argument("LQR control weight is not symmetric positive definite");
    const Eigen::MatrixXd Qs = 0.5 * (Qw + Qw.transpose());
    if (Qs.selfadjointView<Eigen::Lower>().eigenvalues().minCoeff() < 0.0)
        throw std::invalid_argument("LQR state weight is not positive semi-definite");
    Eigen::MatrixXd X = Qs;
    for (int it = 0; it < 1000000; ++it)
    {
        const Eigen::MatrixXd BtX = B.transpose() * X;
        const Eigen::MatrixXd G = (Rw + BtX * B).ldlt().solve(BtX * A);
        Eigen::MatrixXd Xn = A.transpose() * X * A - A.transpose() * X * B * G + Qs;
        Xn = 0.5 * (Xn + Xn.transpose());
        const double change = (Xn - X).cwiseAbs().maxCoeff();
        X = std::move(Xn);
        if (!X.allFinite())
            break;
        if (change <= 1e-13 * std::max(1.0, X.cwiseAbs().maxCoeff()))
        {
            const Eigen::MatrixXd BtXf = B.transpose() * X;
            return (Rw + BtXf * B).ldlt().solve(BtXf * A);
        }
    }
    throw std::runtime_error("discrete Riccati iteration did not converge (is (A, B) stabilisable?)");
}
} // namespace gbt::model
