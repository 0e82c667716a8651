#pragma once
// Vapour properties for the evaporation source, MODEL.md §3: the saturated vapour density at
// the (isothermal) drop temperature, c_f = p_sat(T) M / (R T) (ideal gas), with p_sat of water
// from Antoine's correlation (two ranges: 1–100 °C and 99–374 °C; within ~1 % of the steam
// tables there). Units: K, Pa, kg/m³, kg/mol.
namespace granula {

inline constexpr double kGasConstant = 8.314462618;   // J/(mol K)
inline constexpr double kWaterMolarMass = 0.01801528; // kg/mol

// Antoine: log10(p / mmHg) = A − B / (C + T/°C). Valid for 274 K < T < 647 K.
double waterSaturationPressure(double temperature);
// c_f = p_sat M / (R T).
double saturatedVapourDensity(double temperature, double molarMass = kWaterMolarMass);

} // namespace granula
