#include "analysis/granule_report.hpp"

#include "io/plot.hpp"

#include <fmt/format.h>

#include <fstream>
#include <numeric>

namespace granula {

GranuleMeasures writeGranuleReport(const std::filesystem::path& dir, const std::vector<Vec3>& x,
                                   const std::vector<double>& r, const RunFacts& facts) {
    std::filesystem::create_directories(dir);
    const GranuleMeasures m = measureGranule(x, r);
    const double rMean =
        r.empty() ? 0.0 : std::accumulate(r.begin(), r.end(), 0.0) / double(r.size());
    {
        std::ofstream j(dir / "granule.json");
        j << "{\n";
        j << fmt::format("  \"packing_density_hull\": {:.6g},\n", m.packingDensityHull);
        j << fmt::format("  \"packing_density_equivalent_sphere\": {:.6g},\n",
                         m.packingDensityEquivalentSphere);
        j << fmt::format("  \"solid_volume\": {:.6g},\n", m.solidVolume);
        j << fmt::format("  \"hull_volume\": {:.6g},\n", m.hullVolume);
        j << fmt::format("  \"equivalent_radius\": {:.6g},\n", m.equivalentRadius);
        j << fmt::format("  \"outer_radius\": {:.6g},\n", m.outerRadius);
        j << fmt::format("  \"radius_of_gyration\": {:.6g},\n", m.radiusOfGyration);
        j << fmt::format("  \"mean_coordination\": {:.6g},\n", m.meanCoordination);
        j << fmt::format("  \"particles\": {},\n", m.particles);
        j << fmt::format("  \"granule_particles\": {},\n", m.granule);
        j << fmt::format("  \"strays\": {},\n", m.strays);
        j << fmt::format("  \"centre_of_mass\": [{:.6g}, {:.6g}, {:.6g}],\n", m.centreOfMass.x,
                         m.centreOfMass.y, m.centreOfMass.z);
        if (facts.liquidLeft) j << fmt::format("  \"liquid_left\": {:.6g},\n", *facts.liquidLeft);
        if (facts.liquidOnWalls)
            j << fmt::format("  \"liquid_on_walls\": {:.6g},\n", *facts.liquidOnWalls);
        if (facts.dry) j << fmt::format("  \"dry\": {},\n", *facts.dry ? 1 : 0);
        if (facts.stalled) j << fmt::format("  \"stalled\": {},\n", *facts.stalled ? 1 : 0);
        if (facts.granuleDry)
            j << fmt::format("  \"granule_dry\": {},\n", *facts.granuleDry ? 1 : 0);
        if (facts.wallFilmsLeft)
            j << fmt::format("  \"wall_films_left\": {},\n", *facts.wallFilmsLeft ? 1 : 0);
        if (facts.liquidAtGranule)
            j << fmt::format("  \"liquid_at_granule\": {:.6g},\n", *facts.liquidAtGranule);
        if (facts.box && m.granule) {
            const BoxClearance b = boxClearance(m, facts.box->first, facts.box->second);
            const bool touches = b.gap < kTouchingGapOverRadius * rMean;
            j << fmt::format("  \"box_gap\": {:.6g},\n", b.gap);
            j << fmt::format("  \"box_gap_side\": \"{}\",\n", b.side);
            j << fmt::format("  \"touches_box\": {},\n", touches ? 1 : 0);
            if (touches)
                fmt::print(stderr,
                           "warning: the granule touches the box's {} side (gap {:.3g} m, within "
                           "{:g} r): its shape there may be the wall's; a larger domain keeps "
                           "it clear\n",
                           b.side, b.gap, kTouchingGapOverRadius);
        }
        j << fmt::format("  \"simulated_time\": {:.6g},\n", facts.simulatedTime);
        j << fmt::format("  \"wall_time\": {:.6g}\n", facts.wallTime);
        j << "}\n";
    }
    {
        std::ofstream p(dir / "radial_profile.csv");
        p << "r_inner,r_outer,solid_fraction\n";
        const auto cluster = largestCluster(x, r);
        std::vector<Vec3> gx;
        std::vector<double> gr;
        for (auto i : cluster) gx.push_back(x[i]), gr.push_back(r[i]);
        for (const auto& b : radialProfile(gx, gr, m.centreOfMass, rMean, m.outerRadius + rMean))
            p << fmt::format("{:.6g},{:.6g},{:.6g}\n", b.inner, b.outer, b.solidFraction);
    }
    {
        // Slab |z - z_com| < 2 r (two diameters thick) of the granule (strays left out, as in
        // every figure of MODEL.md §5), coordinates relative to the centre of mass.
        std::ofstream c(dir / "cross_section.csv");
        c << "x,y,z,radius\n";
        for (auto i : largestCluster(x, r)) {
            const Vec3 d = x[i] - m.centreOfMass;
            if (std::abs(d.z) < 2.0 * rMean)
                c << fmt::format("{:.6g},{:.6g},{:.6g},{:.6g}\n", d.x, d.y, d.z, r[i]);
        }
    }
    plot("plot_cross_section.py",
         {(dir / "cross_section.csv").string(), (dir / "cross_section.png").string(),
          fmt::format("packing density {:.3f} (hull), {} particles, {} strays",
                      m.packingDensityHull, m.granule, m.strays)});
    return m;
}

} // namespace granula
