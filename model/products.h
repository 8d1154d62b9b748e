// SPDX-License-Identifier: BSD-3-Clause
// The pairwise products of the body velocities of one evaluation (shared by the force parts).
#pragma once

#include <array>

namespace subsim {

// The pairwise products of the body velocities, formed once per evaluation and shared by the
// rigid-body terms and the hydrodynamic monomials.
template <typename T>
struct Products {
  T uu, uv, uw, up, uq, ur, vv, vw, vp, vq, vr, ww, wp, wq, wr, pp, pq, pr, qq, qr, rr;
  explicit Products(const std::array<T, 6>& n)
      : uu(n[0] * n[0]),
        uv(n[0] * n[1]),
        uw(n[0] * n[2]),
        up(n[0] * n[3]),
        uq(n[0] * n[4]),
        ur(n[0] * n[5]),
        vv(n[1] * n[1]),
        vw(n[1] * n[2]),
        vp(n[1] * n[3]),
        vq(n[1] * n[4]),
        vr(n[1] * n[5]),
        ww(n[2] * n[2]),
        wp(n[2] * n[3]),
        wq(n[2] * n[4]),
        wr(n[2] * n[5]),
        pp(n[3] * n[3]),
        pq(n[3] * n[4]),
        pr(n[3] * n[5]),
        qq(n[4] * n[4]),
        qr(n[4] * n[5]),
        rr(n[5] * n[5]) {}
};

}  // namespace subsim
