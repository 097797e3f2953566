#include "low_discrepancy.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace fishrl {
namespace {

void check_dims(int dims, const char* what) {
  if (dims < 1 || dims > kMaxLowDiscrepancyDims)
    throw std::invalid_argument(std::string(what) + " supports 1 to " +
                                std::to_string(kMaxLowDiscrepancyDims) + " dimensions, asked for " +
                                std::to_string(dims));
}

// Joe & Kuo, new-joe-kuo-6.21201, dimensions 2..9: degree s of the primitive polynomial, its inner
// coefficients a (bit s-2 is the x^(s-1) term ... bit 0 the x term), and the initial direction numbers
// m_1..m_s.
struct Primitive {
  int s;
  uint32_t a;
  uint32_t m[5];
};
constexpr Primitive kJoeKuo[kMaxLowDiscrepancyDims - 1] = {
    {1, 0, {1}},               // x + 1
    {2, 1, {1, 3}},            // x^2 + x + 1
    {3, 1, {1, 3, 1}},         // x^3 + x + 1
    {3, 2, {1, 1, 1}},         // x^3 + x^2 + 1
    {4, 1, {1, 1, 3, 3}},      // x^4 + x + 1
    {4, 4, {1, 3, 5, 13}},     // x^4 + x^3 + 1
    {5, 2, {1, 1, 5, 5, 17}},  // x^5 + x^2 + 1
    {5, 4, {1, 1, 5, 5, 5}},   // x^5 + x^3 + 1
};

constexpr int kPrimes[kMaxLowDiscrepancyDims] = {2, 3, 5, 7, 11, 13, 17, 19, 23};

}  // namespace

SobolSequence::SobolSequence(int dims, uint64_t seed) : dims_(dims) {
  check_dims(dims, "Sobol");
  direction_.assign(size_t(dims) * 32, 0);
  for (int k = 0; k < 32; ++k) direction_[k] = 1u << (31 - k);  // dimension 1: van der Corput
  for (int d = 1; d < dims; ++d) {
    const Primitive& p = kJoeKuo[d - 1];
    uint32_t* v = &direction_[size_t(d) * 32];
    for (int k = 0; k < p.s; ++k) v[k] = p.m[k] << (31 - k);
    // Bratley & Fox's recurrence for the rest of the direction numbers.
    for (int k = p.s; k < 32; ++k) {
      v[k] = v[k - p.s] ^ (v[k - p.s] >> p.s);
      for (int j = 1; j < p.s; ++j)
        if ((p.a >> (p.s - 1 - j)) & 1u) v[k] ^= v[k - j];
    }
  }
  shift_.assign(dims, 0);
  if (seed != 0) {
    std::mt19937_64 rng(seed);
    for (auto& s : shift_) s = uint32_t(rng() >> 32);
  }
}

std::vector<double> SobolSequence::point(uint64_t index) const {
  if (index >> 32) throw std::out_of_range("Sobol index beyond 2^32");
  const uint64_t gray = index ^ (index >> 1);
  std::vector<double> x(dims_);
  for (int d = 0; d < dims_; ++d) {
    uint32_t v = shift_[d];
    for (int k = 0; k < 32; ++k)
      if ((gray >> k) & 1u) v ^= direction_[size_t(d) * 32 + k];
    x[d] = std::ldexp(double(v), -32);
  }
  return x;
}

int HaltonSequence::base(int dim) { return kPrimes[dim]; }

HaltonSequence::HaltonSequence(int dims, uint64_t seed) : dims_(dims) {
  check_dims(dims, "Halton");
  std::mt19937_64 rng(seed);
  perm_.resize(dims);
  for (int d = 0; d < dims; ++d) {
    const int b = kPrimes[d];
    // Enough digits for double precision: b^-digits < 2^-53.
    const int digits = int(std::ceil(53 / std::log2(double(b))));
    perm_[d].assign(digits, std::vector<uint8_t>(b));
    for (auto& p : perm_[d]) {
      for (int i = 0; i < b; ++i) p[i] = uint8_t(i);
      if (seed == 0) continue;
      for (int i = b - 1; i > 0; --i) std::swap(p[i], p[rng() % uint64_t(i + 1)]);  // Fisher-Yates
    }
  }
}

std::vector<double> HaltonSequence::point(uint64_t index) const {
  std::vector<double> x(dims_);
  for (int d = 0; d < dims_; ++d) {
    const uint64_t b = uint64_t(kPrimes[d]);
    const double inv = 1.0 / double(b);
    double scale = inv, v = 0;
    uint64_t n = index;
    // Every digit position is mapped, the index's trailing zeros too: with permutations, digit 0 need not
    // stay 0, and a permutation that depends only on the position keeps each b^-k interval's single point.
    for (const auto& p : perm_[d]) {
      v += p[n % b] * scale;
      n /= b;
      scale *= inv;
    }
    x[d] = std::min(v, std::nextafter(1.0, 0.0));
  }
  return x;
}

}  // namespace fishrl
