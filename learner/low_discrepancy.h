// Low-discrepancy points in [0, 1)^d for the gait search's space-filling samples: Sobol and Halton, each with
// an optional seeded randomisation that keeps its stratification. Point i depends on i alone (random access),
// so a gait's index is its key and a larger budget extends a search without changing the points already run.
#pragma once
#include <cstdint>
#include <vector>

namespace fishrl {

// The gait has 9 parameters (A1..A4, omega, p1..p4); both sequences support that many dimensions.
inline constexpr int kMaxLowDiscrepancyDims = 9;

// Sobol points with Joe & Kuo's direction numbers (new-joe-kuo-6.21201, "better two-dimensional projections";
// dimension 1 is van der Corput), in Gray-code order like their reference code and scipy. The first 2^m
// points are a (t, m, d)-net in base 2: every dimension alone has exactly one point in each interval
// [k/2^m, (k+1)/2^m), and dimensions 1 and 2 together one in each 2^-a x 2^-b box with a + b = m.
// seed != 0 XORs each dimension with a random 32-bit digital shift, which keeps the net property.
class SobolSequence {
 public:
  SobolSequence(int dims, uint64_t seed);
  std::vector<double> point(uint64_t index) const;  // index < 2^32
  int dims() const { return dims_; }

 private:
  int dims_;
  std::vector<uint32_t> direction_;  // dims x 32: V_k of each dimension
  std::vector<uint32_t> shift_;
};

// Halton points: dimension j is the radical inverse of the index in the j-th prime base. The first b^k
// points have exactly one point in each interval [m/b^k, (m+1)/b^k) of a dimension with base b.
// seed != 0 applies a random permutation of the digits at each digit position (per dimension), which keeps
// that stratification and breaks the correlation of the larger bases' projections.
class HaltonSequence {
 public:
  HaltonSequence(int dims, uint64_t seed);
  std::vector<double> point(uint64_t index) const;
  int dims() const { return dims_; }
  static int base(int dim);

 private:
  int dims_;
  // perm_[dim][position] is a permutation of 0..base-1 (identity when unseeded).
  std::vector<std::vector<std::vector<uint8_t>>> perm_;
};

}  // namespace fishrl
