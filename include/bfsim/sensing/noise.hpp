// Bearing noise on the unit circle and sphere, drawn from a seeded stream.
#pragma once

#include "bfsim/core/bearing.hpp"
#include "bfsim/core/random.hpp"

namespace bfsim {

// A von Mises angle [rad] with concentration kappa (mean 0): Best & Fisher (1979).
// E[cos] = I1(kappa) / I0(kappa).
double sample_von_mises(double kappa, RandomStreams& rng, Stream s);

// A direction from the von Mises-Fisher distribution on S^2 around the unit vector mu, with
// concentration kappa: the cosine to mu by inversion (Wood 1994, exact for S^2), the azimuth
// uniform. E[cos] = coth(kappa) - 1 / kappa.
Vec3 sample_vmf3(const Vec3& mu, double kappa, RandomStreams& rng, Stream s);

}  // namespace bfsim
