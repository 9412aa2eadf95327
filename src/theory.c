#include "theory.h"

#include <math.h>

double theory_viscosity(double n, double dt, double kT, double m)
{
    double l = dt * sqrt(kT / m);
    return (m / dt) * (l * l * (n * n / (n - 1.0) - 0.5 * n) + (n - 1.4) / 24.0);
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
