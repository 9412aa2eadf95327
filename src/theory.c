#include "theory.h"

#include <math.h>

double theory_viscosity_at_plus_a(double n, double dt, double kT, double m)
{
    double l = dt * sqrt(kT / m);
    return (m / dt) * (l * l * (n * n / (n - 1.0) - 0.5 * n) + (n - 1.4) / 24.0);
}

double theory_viscosity_at_minus_a(double n, double dt, double kT, double m)
{
    double w = n - 1.0 + exp(-n); /* n times the chance that a particle shares its cell */
    return n * kT * dt * (n / w - 0.5) + m * w / (12.0 * dt);
}

double theory_viscosity_srd(double n, double dt, double kT, double m, double alpha)
{
    double w = n - 1.0 + exp(-n), s = sin(alpha);
    return 0.5 * n * kT * dt * (n / (w * s * s) - 1.0) + m * w * (1.0 - cos(alpha)) / (12.0 * dt);
}

double theory_retention(double n, int angular)
{
    double e = exp(-n);
    return angular ? 1.5 / n * (1.0 - e) - 0.5 * e : (1.0 - e) / n;
}

double theory_diffusion(double n, double dt, double kT, double m)
{
    double e = exp(-n);
    return kT * dt / m * (2.0 * n / (2.0 * n - 3.0 + (n + 3.0) * e) - 0.5);
}
