#pragma once
/// \file bfloat16.hpp
/// bfloat16: the upper 16 bits of an IEEE float (8 exponent bits, 8 significant bits, relative
/// rounding 2^-9). The smoother of the float multigrid reads its coefficients in this form: a
/// Gauss-Seidel sweep is limited by the memory traffic of its coefficients, which this halves,
/// and a smoother only has to damp rough error (perturbing its coefficients by 0.2% changes the
/// sweep by as much, not the operator the cycle corrects, whose residuals stay in float).

#include <cstdint>
#include <cstring>

namespace otmesh {

struct bfloat16 {
    std::uint16_t bits = 0;

    bfloat16() = default;
    /// Round to nearest, ties to even (finite values; the coefficients of a stencil are).
    explicit bfloat16(float f) {
        std::uint32_t u;
        std::memcpy(&u, &f, sizeof u);
        u += 0x7fffu + ((u >> 16) & 1u);
        bits = std::uint16_t(u >> 16);
    }
    explicit bfloat16(double d) : bfloat16(float(d)) {}
    explicit bfloat16(int i) : bfloat16(float(i)) {}

    operator float() const {
        const std::uint32_t u = std::uint32_t(bits) << 16;
        float f;
        std::memcpy(&f, &u, sizeof f);
        return f;
    }
    explicit operator double() const { return double(float(*this)); }

    bfloat16& operator+=(bfloat16 o) { return *this = bfloat16(float(*this) + float(o)); }
};

}  // namespace otmesh
