#include "evaporation/vapour.hpp"

#include <cmath>

namespace granula {

double waterSaturationPressure(double temperature) {
    const double tc = temperature - 273.15;
    // Coefficients for mmHg and °C; the upper set above the normal boiling point.
    const bool high = tc > 100.0;
    const double A = high ? 8.14019 : 8.07131, B = high ? 1810.94 : 1730.63,
                 C = high ? 244.485 : 233.426;
    return std::pow(10.0, A - B / (C + tc)) * 133.322368;
}

double saturatedVapourDensity(double temperature, double molarMass) {
    return waterSaturationPressure(temperature) * molarMass / (kGasConstant * temperature);
}

} // namespace granula
