// The sampling and shading kernels written once over a lane type L (Lanes<float>, Lanes<double>
// or a SIMD specialisation). Included inside a namespace, without a guard: by sampling.h in
// namespace lucent, and by src/render/lane_kernels.h in each instruction set's kernel namespace,
// so that every instruction set instantiates them compiled for itself.
// NOLINTBEGIN(llvm-header-guard)

// a + f (b - a), as one fused multiply-add where the lanes have one.
template <class L>
[[gnu::always_inline]] inline typename L::V lerpLanes(typename L::V a,
                                                      typename L::V b,
                                                      typename L::V f) {
    return L::fma(f, L::sub(b, a), a);
}

// Trilinear interpolation of a cell's corners c[dx + 2 dy + 4 dz]: along x, then y, then z.
template <class L>
[[gnu::always_inline]] inline typename L::V trilinearCorners(const typename L::V c[8],
                                                             typename L::V fx,
                                                             typename L::V fy,
                                                             typename L::V fz) {
    const auto c00 = lerpLanes<L>(c[0], c[1], fx), c10 = lerpLanes<L>(c[2], c[3], fx);
    const auto c01 = lerpLanes<L>(c[4], c[5], fx), c11 = lerpLanes<L>(c[6], c[7], fx);
    return lerpLanes<L>(lerpLanes<L>(c00, c10, fy), lerpLanes<L>(c01, c11, fy), fz);
}

// The index-space gradient from central differences at a cell's corners (g[axis][corner], in
// voxel units times 2), weighted as the trilinear value.
template <class L>
[[gnu::always_inline]] inline void gradientFromCornerDifferences(const typename L::V g[3][8],
                                                                 typename L::V fx,
                                                                 typename L::V fy,
                                                                 typename L::V fz,
                                                                 typename L::V out[3]) {
    for (int a = 0; a < 3; ++a) out[a] = L::mul(trilinearCorners<L>(g[a], fx, fy, fz), L::set(0.5));
}

// The lookup table position of value v: entry i, fraction f (clamped to [0, last]; NaN reads
// entry 0, as the baked table's lookup).
template <class L>
[[gnu::always_inline]] inline void tablePosition(
    typename L::V v, float lower, float invBin, float last, typename L::I& i, typename L::V& f) {
    auto t = L::mul(L::sub(v, L::set(lower)), L::set(invBin));
    t = L::min(L::max(t, L::set(0)), L::set(last));
    i = L::truncate(t);
    f = L::sub(t, L::toReal(i));
}

// table[i] + f (table[i + next] - table[i]).
template <class L>
[[gnu::always_inline]] inline typename L::V tableLerp(const float* table,
                                                      typename L::I i,
                                                      int next,
                                                      typename L::V f) {
    return lerpLanes<L>(L::gather(table, i), L::gather(table, L::addInt(i, next)), f);
}

// A 3x3 matrix (scalars) times a 3-vector of lanes: out[r] = m[r][0] x + (m[r][1] y + m[r][2] z).
template <class L, class S>
[[gnu::always_inline]] inline void transformLanes(const S (&m)[3][3],
                                                  const typename L::V in[3],
                                                  typename L::V out[3]) {
    for (int r = 0; r < 3; ++r) {
        out[r] = L::fma(L::set(m[r][0]), in[0],
                        L::fma(L::set(m[r][1]), in[1], L::mul(L::set(m[r][2]), in[2])));
    }
}

// ndl^power from a table of it at i / size (size + 1 entries), linear in between.
template <class L>
[[gnu::always_inline]] inline typename L::V specularFromTable(const float* table,
                                                              int size,
                                                              typename L::V ndl) {
    const auto t = L::mul(L::min(ndl, L::set(1)), L::set(size));
    const auto i = L::minInt(L::truncate(t), size - 1);
    return tableLerp<L>(table, i, 1, L::sub(t, L::toReal(i)));
}

// The shading parameters of Blinn-Phong.
struct PhongTerms {
    double ambient = 0, diffuse = 0, specular = 0;
};

// Two-sided Blinn-Phong with a headlight (h = l), faded in with the gradient magnitude
// (weightScale = 1 / the magnitude of full shading): rgb <- rgb * diffuse + specular.
// gw: the world gradient; power(ndl) gives ndl^specularPower.
template <class L, class S, class Power>
[[gnu::always_inline]] inline void blinnPhong(const typename L::V gw[3],
                                              const S light[3],
                                              S weightScale,
                                              const PhongTerms& k,
                                              Power&& power,
                                              typename L::V rgb[3]) {
    using V = typename L::V;
    const V zero = L::set(0), one = L::set(1);
    const V gm = L::sqrt(L::fma(gw[0], gw[0], L::fma(gw[1], gw[1], L::mul(gw[2], gw[2]))));
    const V w = L::min(one, L::mul(gm, L::set(weightScale)));
    const V dl = L::fma(gw[0], L::set(light[0]),
                        L::fma(gw[1], L::set(light[1]), L::mul(gw[2], L::set(light[2]))));
    const V ndl = L::keep(L::greater(gm, zero), L::div(L::abs(dl), gm));
    const V diffuse =
        L::fma(L::set(k.diffuse), L::add(L::mul(w, ndl), L::sub(one, w)), L::set(k.ambient));
    const V spec =
        L::keep(L::greater(ndl, zero), L::mul(L::mul(L::set(k.specular), w), power(ndl)));
    for (int c = 0; c < 3; ++c) rgb[c] = L::fma(rgb[c], diffuse, spec);
}

// NOLINTEND(llvm-header-guard)
