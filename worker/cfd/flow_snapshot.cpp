// Flow::snapshot / Flow::restore: the developed-flow cache's view of the solver state.
#include <stdexcept>
#include <string>

#include "cfd/flow.h"

namespace fishrl::cfd {

Flow::Snapshot Flow::snapshot() const {
  Snapshot s;
  s.nx = lay_.nx, s.ny = lay_.ny, s.t = t_, s.dt_cfl_g = dt_cfl_g_;
  s.u.assign(u_[0].begin(), u_[0].end());
  s.v.assign(u_[1].begin(), u_[1].end());
  s.p.assign(p_.begin(), p_.end());
  return s;
}

void Flow::restore(const Snapshot& s) {
  const std::size_t n = lay_.size();
  if (s.nx != lay_.nx || s.ny != lay_.ny || s.u.size() != n || s.v.size() != n || s.p.size() != n)
    throw std::invalid_argument("Flow::restore: snapshot of a " + std::to_string(s.nx) + "x" +
                                std::to_string(s.ny) + " grid does not fit this " + std::to_string(lay_.nx) +
                                "x" + std::to_string(lay_.ny) + " flow");
  std::copy(s.u.begin(), s.u.end(), u_[0].begin());
  std::copy(s.v.begin(), s.v.end(), u_[1].begin());
  std::copy(s.p.begin(), s.p.end(), p_.begin());
  t_ = s.t;
  dt_last_ = 0;
  dt_cfl_g_ = s.dt_cfl_g;
}

}  // namespace fishrl::cfd
