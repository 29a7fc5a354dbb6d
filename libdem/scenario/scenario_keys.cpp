// The scenario keys' table (scenario_keys.hpp). Defaults are printed from the spec structs'
// own default values (scenario.hpp and the stage, builder and stepper headers), so that the
// table does not restate them.
#include "thermodem/scenario/scenario_keys.hpp"

#include "thermodem/core/thread_team.hpp"
#include "thermodem/core/types.hpp"
#include "thermodem/scenario/scenario.hpp"
#include "thermodem/scenario/key_builders.hpp"
#include "thermodem/scenario/yaml_fields.hpp"
#include "thermodem/stepper/stepper_settings.hpp"

#include <cmath>
#include <iterator>
#include <map>
#include <stdexcept>

namespace dem {

using namespace key_builders;

namespace {


// A schedule stage's stepper setting, as stepper/stepper_settings.hpp describes it.
ScenarioKey stepper_setting_key(const StepperSettingSpec& spec) {
  if (spec.count)
    return integer("stages[].schedule", spec.key, static_cast<long long>(spec.lower), static_cast<long long>(spec.upper),
                   KeyNeed::optional, default_text(spec), spec.meaning);
  return number("stages[].schedule", spec.key, spec.unit,
                in(spec.lower, spec.lower_open, spec.upper, false), KeyNeed::optional, default_text(spec), spec.meaning);
}

// The top level and `sample`.
std::vector<ScenarioKey> top_and_sample_keys() {
  const Scenario sc;
  const PackingSpec pack;
  const InclusionSpec inc;
  const NotchSpec notch;
  return {
      base("", "name", KeyKind::string, req, "", "the run's name (the default output folder is `out/<name>`)"),
      base("", "seed", KeyKind::unsigned_integer, opt, text(sc.seed, 0),
           "the seed of every random choice (packing, inclusions) unless a section gives its own"),
      integer("", "threads", 0, kMaxThreads, opt, std::to_string(sc.threads),
              "the engine's threads: at most this many (0: all the CPUs, `OMP_NUM_THREADS`, else the machine's), as "
              "many as measure fastest, measured again as the run goes (fewer where other processes hold the cores; "
              "1: one thread); `--threads` overrides it; the results do not depend on it"),
      base("", "sample", KeyKind::map, req, "", "the sample: `build` a packed cube or `load` a sample file"),
      base("", "materials", KeyKind::map, req, "", "the micro parameters of the phases' bonds"),
      base("", "integrator", KeyKind::map, opt, "", "the time integration"),
      base("", "temperature", KeyKind::map, opt, "", "the initial temperature"),
      base("", "stages", KeyKind::list, req, "",
           "the virtual tests run in order, each a map with one key: `dilatometry`, `tensile`, `relax`, `schedule` "
           "or `thermal` (section `stages[]`)"),
      base("", "output", KeyKind::map, opt, "", "the time series' and snapshots' sampling"),
      base("", "guards", KeyKind::map, opt, "",
           "the thresholds of the physics guards (docs/reliability.md, \"Physics guards\"), each > 0 or `inf` to turn "
           "that guard off"),
      base("", "failure", KeyKind::map, opt, "", "the failure rule past eq. 14 (section `failure`)"),
      base("", "stepper", KeyKind::map, opt, "",
           "the mode of the FMU's and Python's stepper (section `stepper.thermal`); a `schedule` stage steps in "
           "uniform mode"),
      base("", "reference", KeyKind::map, opt, "",
           "the phases' macroscopic properties (paper Table 1): adds the Hashin-Shtrikman bounds on E_M and alpha_M "
           "and Selsing's pressure to the summary"),

      conditional(base("sample", "build", KeyKind::map, opt, "", "pack and bond a cubic sample"),
                  "exactly one of `build`, `load`"),
      conditional(base("sample", "load", KeyKind::path, opt, "",
                       "a sample file written by `thermodem pack --out FILE.h5`, instead "
                       "of packing one"),
                  "exactly one of `build`, `load`"),
      base("sample", "inclusions", KeyKind::map, opt, "",
           "random spherical inclusions placed in the built or loaded sample (paper section 6): their elements "
           "take the inclusion material"),
      base("sample", "notch", KeyKind::map, opt, "",
           "a straight pre-cut notch: the bonds crossing a half-plane removed before loading, as a saw cut "
           "(docs/notched-bar.md); `broken_bonds` and `crack_area_density` then count only what breaks under load, "
           "and the summary's `notch` gives the cut (`precut_bonds`, `precut_crack_area_density_per_m`)"),

      integer("sample.build", "elements", 8, kNoMax, req, "", "the number of elements (spheres)"),
      number("sample.build", "box_side_m", "m", gt(0), req, "", "the cube's side"),
      number("sample.build", "radius_range", "1", in(0, false, 1, true), opt, text(pack.radius_range),
             "radii uniform in r_mean (1 -+ range/2) (paper section 4.3)"),
      number("sample.build", "solid_fraction", "1", in(0, true, 0.74, true), opt, text(pack.solid_fraction),
             "the target solid fraction; sets the mean radius"),
      base("sample.build", "seed", KeyKind::unsigned_integer, opt, "the scenario's `seed`", "the packing's seed"),
      number("sample.build", "face_tolerance", "mean radii", gt(0), opt, text(pack.face_tolerance),
             "an element is on a face (loaded by the tensile test) when its surface is within this many mean radii "
             "of the face"),
      choice("sample.build", "boundary", {"walls", "periodic"}, packing_boundary_name(pack.boundary),
             "`periodic`: pack a periodic cube and cut it along its faces (the bulk has the target solid fraction at "
             "every size); `walls`: pack against six rigid walls (the paper's box)"),

      conditional(number("sample.inclusions", "volume_fraction", "1", in(0, false, 0.6, false), opt,
                         text(inc.volume_fraction), "the inclusions' volume / the box volume"),
                  "required unless `centred_single: true`"),
      number("sample.inclusions", "mean_radius_m", "m", gt(0), opt, text(inc.mean_radius_m),
             "the inclusions' mean radius"),
      number("sample.inclusions", "radius_spread", "1", in(0, false, 1, true), opt, text(inc.radius_spread),
             "radii uniform in mean (1 -+ spread)"),
      base("sample.inclusions", "seed", KeyKind::unsigned_integer, opt, "the scenario's `seed`",
           "the placement's seed"),
      base("sample.inclusions", "centred_single", KeyKind::flag, opt, text(inc.centred_single, 'b'),
           "one inclusion of `mean_radius_m` at the box centre (Selsing's check); `volume_fraction` then optional"),

      choice("sample.notch", "normal", {"x", "y", "z"}, std::string(1, "xyz"[notch.normal_axis]),
             "the notch plane's normal axis (x: across the tensile test's load, a mode-I crack)"),
      number("sample.notch", "position_m", "m", finite(), req, "",
             "the plane's coordinate along `normal`, strictly inside the box (a built cube spans [0, box_side_m])"),
      choice("sample.notch", "face", {std::begin(kFaceNames), std::end(kFaceNames)}, kFaceNames[static_cast<int>(notch.face)],
             "the face the notch is cut from; its axis must differ from `normal`"),
      number("sample.notch", "depth_m", "m", gt(0), req, "",
             "how far the notch reaches from `face` into the sample (less than the box's extent along that axis); a "
             "bond is cut when the segment between its centres crosses the plane less than this far from the face")
  };
}

// `materials`, `materials.<phase>` and a material file.
std::vector<ScenarioKey> material_keys() {
  const Scenario sc;
  const Material mat;
  const std::string phase = "materials.<phase>";
  return {
      base("materials", "matrix", KeyKind::map, req, "", "the matrix material, phase 0 (section `materials.<phase>`)"),
      conditional(base("materials", "inclusion", KeyKind::map, opt, "",
                       "the inclusion material, phase 1 (section `materials.<phase>`)"),
                  "required when `sample.inclusions` places inclusions"),
      choice("materials", "interface_bonds", {std::begin(kInterfaceBondsNames), std::end(kInterfaceBondsNames)},
             kInterfaceBondsNames[static_cast<int>(sc.interface_bonds)],
             "the bonds between the phases: a series mix of both phases' micro parameters, or the matrix's (the "
             "paper's rule; docs/paper-reproduction.md, \"The interface rule\", has why series is the default)"),

      base(phase, "file", KeyKind::path, opt, "",
           "a calibrated material file (`scenarios/materials/*.yaml`, section `(material file)`), whose values the "
           "other keys given here override"),
      base(phase, "name", KeyKind::string, opt, "`matrix` or `inclusion` (a material file: its name)",
           "the material's name in reports"),
      conditional(number(phase, "E_mu_Pa", "Pa", gt(0), opt, "", "the beams' Young's modulus E_mu"),
                  "required unless `file` gives it"),
      conditional(number(phase, "R_mu", "1", in(0, true, 2, false), opt, "",
                         "the beam radius ratio: beam radius = R_mu x the mean radius of its two elements"),
                  "required unless `file` gives it"),
      number(phase, "nu_mu", "1", in(-1, true, 0.5, true), opt, text(mat.nu_mu),
             "the beams' Poisson ratio (G_mu = E_mu / (2 (1 + nu_mu)))"),
      conditional(number(phase, "alpha_mu_per_K", "1/K", finite(), opt, "",
                         "the linear thermal expansion of the beams' free length"),
                  "required unless `file` gives it"),
      conditional(number(phase, "density_kg_per_m3", "kg/m^3", gt(0), opt, "", "the elements' density"),
                  "required unless `file` gives it"),
      [&] {
        ScenarioKey k = base(phase, "sigma_f_mu_Pa", KeyKind::number_or_inf, opt, text(mat.sigma_f_mu_Pa),
                             "the elements' hydrostatic failure threshold (eq. 14); `inf`: the phase never breaks");
        k.unit = "Pa";
        return k;
      }(),

      number(phase, "conductivity_W_per_m_K", "W/(m K)", ge(0), opt, "0 (not given)",
             "the heat conductivity k; the bonds conduct G = k A / L (docs/thermal.md)"),
      number(phase, "specific_heat_J_per_kg_K", "J/(kg K)", ge(0), opt, "0 (not given)",
             "the specific heat c_p; an element's heat capacity is density c_p Omega_i (docs/thermal.md)"),
      conditional(number(phase, "fracture_energy_J_per_m2", "J/m^2", gt(0), opt, "none",
                         "the fracture energy G_f the softening rule dissipates per crack area (docs/softening.md). "
                         "Glass: G_f = K_Ic^2 / E = (0.75 MPa m^0.5)^2 / 72 GPa = 7.8 J/m^2 (K_Ic of soda-lime glass "
                         "0.7-0.8 MPa m^0.5: Wiederhorn, J. Am. Ceram. Soc. 52 (1969) 99-105, fracture surface "
                         "energy 3.8-4.5 J/m^2 = G_f / 2). Alumina: (3.5 MPa m^0.5)^2 / 340 GPa = 36 J/m^2 (K_Ic of "
                         "sintered alpha-alumina 3.5 MPa m^0.5: Munro, J. Am. Ceram. Soc. 80 (1997) 1919-1928)"),
                  "required for a phase that can break under `failure.rule: softening`"),

      base("(material file)", "material", KeyKind::map, req, "", "the material: the keys of `materials.<phase>`"),
      base("(material file)", "calibration", KeyKind::map, opt, "",
           "the record `thermodem calibrate` wrote (targets, steps); only `targets.nu_M` and `failure_rule` are "
           "read; `targets.nu_M`: the physics guards' reference for a tensile test's nu_M (unless the scenario "
           "overrides E_mu_Pa, R_mu or nu_mu)"),

      choice("(material file).calibration", "failure_rule",
             {std::begin(kFailureRuleNames), std::end(kFailureRuleNames)}, kFailureRuleNames[0],
             "the failure rule of the destructive tests `thermodem calibrate --failure-rule` ran, so the "
             "`failure.rule` the file's `sigma_f_mu_Pa` gives sigma_M_f for (docs/softening.md, \"Calibration\"); "
             "`thermodem calibrate --check` tests under it; a scenario that runs the file under another "
             "`failure.rule` (and does not set `sigma_f_mu_Pa` itself) is a physics warning")
  };
}

// `integrator` and `temperature`.
std::vector<ScenarioKey> integrator_temperature_keys() {
  const Scenario sc;
  const IntegratorSpec integ;
  Interval two_pi = ge(2.0 * kPi);
  two_pi.text = ">= 2*pi = " + text(two_pi.lo) + " (eq. 10 of the paper)";
  return {
      choice("integrator", "scheme", {"velocity_verlet", "tchamwa_wielgosz"},
             integ.scheme == Scheme::velocity_verlet ? "velocity_verlet" : "tchamwa_wielgosz",
             "the explicit scheme: velocity Verlet, or Tchamwa-Wielgosz (numerical damping by `phi`)"),
      number("integrator", "phi", "1", ge(1), opt, text(integ.phi), "the Tchamwa-Wielgosz parameter"),
      number("integrator", "safety_factor_k", "1", two_pi, opt, text(integ.safety_factor_k),
             "dt = the smallest bond oscillation period / k (eq. 10)"),
      number("integrator", "time_step_s", "s", gt(0), opt, "the critical time step",
             "the time step, instead of the critical one"),
      number("integrator", "local_damping", "1", in(0, false, 1, true), opt, text(integ.local_damping),
             "Cundall's non-viscous local damping; the default makes the virtual tests quasi-static (with 0 a "
             "sample rings and its E_M and nu_M are wrong: the physics guards warn)"),

      number("temperature", "initial_K", "K", gt(0), opt, text(sc.initial_temperature_K),
             "the temperature of the sample at bonding (the beams' free length reference) and at the start")
  };
}

// `stages[]` and their sections, `rate_control`, a schedule file.
std::vector<ScenarioKey> stage_keys() {
  const DilatometryStage dil;
  const TensileStage ten;
  const ScheduleStage sch;
  const StepperSettings st;
  std::vector<std::string> relaxations;
  for (unsigned k = 0; k < kRelaxationCount; ++k) relaxations.emplace_back(relaxation_name(static_cast<Relaxation>(k)));
  return {
      base("stages[]", "dilatometry", KeyKind::map, opt, "", "a temperature ramp (virtual dilatometry)"),
      base("stages[]", "tensile", KeyKind::map, opt, "", "a virtual tensile test along x"),
      base("stages[]", "relax", KeyKind::map, opt, "", "iterations at constant temperature and load"),
      base("stages[]", "schedule", KeyKind::map, opt, "",
           "a piecewise-linear T(t) against master time through the Stepper (as an FMI master drives the FMU)"),
      base("stages[]", "thermal", KeyKind::map, opt, "",
           "heat conduction through the bond network with face conditions, staggered with the quasi-static "
           "mechanics: each bond's free length follows its ends' mean temperature (docs/thermal.md)"),

      number("stages[].dilatometry", "delta_T_K", "K", finite(), req, "",
             "the temperature change, non-zero, negative for a cooling; the temperature must stay > 0 K"),
      number("stages[].dilatometry", "dT_per_iteration_K", "K", gt(0), req, "",
             "the ramp's temperature step per iteration"),
      integer("stages[].dilatometry", "relax_iterations", 0, kNoMax, opt, text(dil.relax_iterations),
              "iterations at the final temperature after the ramp"),
      choice("stages[].dilatometry", "solver", {std::begin(kStageSolverNames), std::end(kStageSolverNames)},
             kStageSolverNames[static_cast<int>(dil.solver)],
             "`explicit`: damped dynamics along the ramp; `static`: static equilibria (libdem/static, the zero-rate "
             "limit) at the fits' ends and the ramp's end, the fits' strains between them linear in T, no relaxation; "
             "a sample that can break is solved statically to just before its first break (the ramp's increment "
             "before the predicted temperature) and explicitly from there; `sequential`: a sample that can break, "
             "the paper's failure rule, as a sequence of static equilibria through its break events (each event at "
             "the temperature where the next element reaches its threshold, its cascade re-solved at that "
             "temperature), no loading rate at all (docs/static-damage.md)"),
      base("stages[].dilatometry", "rate_control", KeyKind::map, opt, "off (every increment dT_per_iteration_K)",
           "increments of at most `dT_per_iteration_K` adapted to the kinetic against the elastic energy (section "
           "`rate_control`); the fits then take one point per `dT_per_iteration_K` of the ramp"),
      base("stages[].dilatometry", "fits", KeyKind::list, opt, "none",
           "CTE regressions of the strain against T, each `{key, from_K, to_K}` (section "
           "`stages[].dilatometry.fits[]`), reported in the summary under `key`"),

      base("stages[].dilatometry.fits[]", "key", KeyKind::string, req, "",
           "the summary value's name; must end in `_per_K` (`alpha_M_per_K` is the summary's headline alpha_M)"),
      number("stages[].dilatometry.fits[]", "from_K", "K", gt(0), req, "", "the window's first temperature"),
      number("stages[].dilatometry.fits[]", "to_K", "K", gt(0), req, "",
             "the window's last temperature; must differ from `from_K`"),

      number("stages[].tensile", "displacement_per_iteration_m", "m", gt(0), req, "",
             "the displacement imposed on each x face per iteration, in opposite senses"),
      number("stages[].tensile", "max_strain", "1", gt(0), req, "", "the loading stops when eps_xx reaches it"),
      integer("stages[].tensile", "hold_iterations", 0, kNoMax, opt, text(ten.hold_iterations),
              "iterations held at the final strain"),
      base("stages[].tensile", "frozen", KeyKind::flag, opt, text(ten.frozen, 'b'),
           "no bond breaks during the test (a non-destructive measure of E_M and nu_M)"),
      number("stages[].tensile", "failure_drop", "1", in(0, true, 1, true), opt, text(ten.failure_drop),
             "failure: sigma_xx falls below (1 - failure_drop) x its peak"),
      base("stages[].tensile", "stop_at_failure", KeyKind::flag, opt, text(ten.stop_at_failure, 'b'),
           "end the loading once failure is detected"),
      choice("stages[].tensile", "solver", {std::begin(kStageSolverNames), std::begin(kStageSolverNames) + kElasticStageSolvers},
             kStageSolverNames[static_cast<int>(ten.solver)],
             "`explicit`: damped dynamics at the imposed rate; `static`: static equilibria (libdem/static, the "
             "zero-rate limit) at two equal strain steps to `max_strain`, no hold; needs `frozen: true` or a sample "
             "that cannot break"),

      integer("stages[].relax", "iterations", 1, kNoMax, req, "", "the iterations"),

      conditional(base("stages[].schedule", "points", KeyKind::list, opt, "",
                       "the schedule's points `[t_s, T_K]` (t [s] increasing strictly, T [K] > 0), at least two"),
                  "exactly one of `points`, `file`"),
      conditional(base("stages[].schedule", "file", KeyKind::path, opt, "",
                       "a CSV of the points: a header `time [s],T [K]` (also `[min]`, `[h]`, `T [C]`), one point per "
                       "line, `#` comments"),
                  "exactly one of `points`, `file`"),
      number("stages[].schedule", "master_step_s", "s", gt(0), opt, text(sch.master_step_s),
             "the master step: one advance (and one history record) each"),
      stepper_setting_key(stepper_setting_specs()[0]),
      choice("stages[].schedule", "relaxation", relaxations, relaxation_name(st.relaxation),
             "when an advance relaxes after its ramp: `none` never, `hold` in an advance that holds T, `every_step` "
             "after every ramp"),
      stepper_setting_key(stepper_setting_specs()[1]),
      stepper_setting_key(stepper_setting_specs()[2]),
      stepper_setting_key(stepper_setting_specs()[3]),
      base("stages[].schedule", "rate_control", KeyKind::map, opt, "off (every increment max_dT_per_iteration_K)",
           "ramp increments of at most `max_dT_per_iteration_K` adapted to the kinetic against the elastic energy "
           "(section `rate_control`)"),

      number("rate_control", "kinetic_ratio", "1", gt(0), req, "",
             "the kinetic over the elastic energy of the bonds (K / U) above which the ramp slows, once a bond has "
             "broken (in the stage; a schedule: in the sample): increment sqrt(kinetic_ratio U / K) of the largest, "
             "at least `min_fraction` of it; U evaluated every 20 iterations, K every iteration"),
      number("rate_control", "min_fraction", "1", in(0, true, 1, false), opt, text(RampControl{}.min_fraction),
             "the slowest increment over the largest"),

      base("(schedule file)", "schedule", KeyKind::map, req, "",
           "a thermal schedule for `thermodem branch`: the keys of `stages[].schedule`")
  };
}

// `failure`, `reference`, `guards` and `output`.
std::vector<ScenarioKey> failure_reference_guard_output_keys() {
  const Scenario sc;
  const OutputSpec out;
  const GuardSettings guards;
  Interval pos_or_inf = gt(0);
  pos_or_inf.text = "> 0, or inf (the guard off)";
  const std::string refp = "reference.<phase>";
  return {
      choice("failure", "rule", {std::begin(kFailureRuleNames), std::end(kFailureRuleNames)},
             kFailureRuleNames[static_cast<int>(sc.failure_rule)],
             "once an element's hydrostatic stress reaches sigma_f_mu (eq. 14), the tensile half of its bonds "
             "(eq. 15): `paper`, breaks at once (section 4.5); `softening`, enters a softening law that dissipates "
             "the phase's `fracture_energy_J_per_m2` per facet area before it breaks (docs/softening.md); `nonlocal`, breaks at once, on each element's stress averaged over "
             "the elements of its phase within `nonlocal_radius_m` (docs/nonlocal-failure.md)"),
      conditional(number("failure", "nonlocal_radius_m", "m", gt(0), opt, "none",
                         "the averaging radius l of `rule: nonlocal`: bell weights (1 - r^2/l^2)^2 times the element "
                         "volumes (Bazant & Jirasek, J. Eng. Mech. 128 (2002) 1119-1149); of the order of the glass's "
                         "cohesive length E G_f / sigma_f^2 = 0.2-0.3 mm (K_Ic 0.7-0.8 MPa m^0.5, E 72 GPa, sigma_f "
                         "50 MPa); below the elements' nearest spacing the rule is the paper's"),
                  "required with `rule: nonlocal`, refused with another rule"),

      base("reference", "matrix", KeyKind::map, req, "", "the matrix phase (section `reference.<phase>`)"),
      base("reference", "inclusion", KeyKind::map, req, "", "the inclusion phase (section `reference.<phase>`)"),
      number(refp, "E_Pa", "Pa", gt(0), req, "", "Young's modulus"),
      number(refp, "nu", "1", in(-1, true, 0.5, true), req, "", "Poisson's ratio"),
      number(refp, "alpha_per_K", "1/K", finite(), req, "", "the linear thermal expansion coefficient"),

      number("guards", "escape_fraction", "1", pos_or_inf, opt, text(guards.escape_fraction),
             "an element further outside the sample's box than this fraction of its side has left the sample: the "
             "run stops (exit 1)"),
      number("guards", "kinetic_energy_factor", "1", pos_or_inf, opt, text(guards.kinetic_energy_factor),
             "a warning when the kinetic energy exceeds this factor times the energy the run's thermal and box "
             "strains can store in the bonds"),
      number("guards", "residual_force_ratio", "1", pos_or_inf, opt, text(guards.residual_force_ratio),
             "a warning when a dilatometry's relaxation ends with a larger residual force ratio (largest unbalanced "
             "force over the mean blocked thermal bond force)"),
      number("guards", "kinetic_strain_ratio", "1", pos_or_inf, opt, text(guards.kinetic_strain_ratio),
             "a warning when a stage ends (where its results are read) with kinetic energy above this fraction of the "
             "bonds' elastic energy: not quasi-static"),
      number("guards", "cracking_kinetic_ratio", "1", pos_or_inf, opt, text(guards.cracking_kinetic_ratio),
             "a warning when a ramp that broke bonds has kinetic energy averaging above this fraction of the bonds' "
             "elastic energy after its first break: its damaged state is not quasi-static and depends on the "
             "loading rate (docs/paper-reproduction.md, the rate study)"),
      number("guards", "modulus_fit_mismatch", "1", pos_or_inf, opt, text(guards.modulus_fit_mismatch),
             "a warning when a tensile test's secant E_M is further than this fraction off its least-squares fit"),
      number("guards", "nu_calibration_offset", "1", pos_or_inf, opt, text(guards.nu_calibration_offset),
             "a warning when a tensile test's nu_M_y or nu_M_z is further than this from the phases' calibrated "
             "nu_M (material files' `calibration.targets.nu_M`); one outside (-1, 0.5) always warns"),

      integer("output", "every_iterations", 1, kNoMax, opt, text(out.every_iterations),
              "a `timeseries.csv`/`.h5` row every this many iterations"),
      integer("output", "snapshots_every_iterations", 0, kNoMax, opt,
              text(out.snapshots_every_iterations) + " (none)",
              "ParaView snapshots (`snapshots/*.vtu`, listed in `snapshots/*.pvd`) every this many iterations, at "
              "each stage start and at the end; 0: none")
  };
}

std::vector<ScenarioKey> build_table() {
  std::vector<ScenarioKey> t;
  for (std::vector<ScenarioKey> (*section)() : {top_and_sample_keys, material_keys, integrator_temperature_keys, stage_keys,
                                                failure_reference_guard_output_keys, thermal_stage_keys, stepper_mode_keys}) {
    std::vector<ScenarioKey> keys = section();
    t.insert(t.end(), keys.begin(), keys.end());
  }
  // How the reader's messages state each interval (yaml_fields' Range texts).
  for (ScenarioKey& k : t)
    if (k.kind == KeyKind::number && k.range_text.empty() && std::isfinite(k.lo))
      k.range_text = std::isfinite(k.hi) ? scenario_detail::interval(k.lo, k.lo_open, k.hi, k.hi_open).text
                     : k.lo_open         ? scenario_detail::greater_than(k.lo).text
                                         : scenario_detail::at_least(k.lo).text;
  return t;
}

}  // namespace

const std::vector<ScenarioKey>& scenario_keys() {
  static const std::vector<ScenarioKey> table = build_table();
  return table;
}

std::vector<std::string> scenario_section_keys(const std::string& section) {
  std::vector<std::string> keys;
  for (const ScenarioKey& k : scenario_keys())
    if (k.section == section) keys.push_back(k.key);
  if (keys.empty()) throw std::logic_error("scenario_section_keys: no section '" + section + "' in the table");
  return keys;
}

const ScenarioKey& scenario_key(const std::string& section, const std::string& key) {
  for (const ScenarioKey& k : scenario_keys())
    if (k.section == section && k.key == key) return k;
  throw std::logic_error("scenario_key: the reader asked for '" + key + "' in section '" + section +
                         "', which the key table (scenario_keys.cpp) does not have");
}

std::string scenario_key_type(const ScenarioKey& k) {
  switch (k.kind) {
    case KeyKind::map: return "map";
    case KeyKind::list: return "list";
    case KeyKind::string: return "string";
    case KeyKind::path: return "file name";
    case KeyKind::number: return k.range_text.empty() ? "number" : "number " + k.range_text;
    case KeyKind::number_or_inf: return "number > 0 or inf";
    case KeyKind::integer:
      if (k.max == std::numeric_limits<long long>::max()) return "integer >= " + std::to_string(k.min);
      return "integer in [" + std::to_string(k.min) + ", " + std::to_string(k.max) + "]";
    case KeyKind::unsigned_integer: return "unsigned integer";
    case KeyKind::flag: return "true or false";
    case KeyKind::choice: {
      std::string s = "one of ";
      for (std::size_t i = 0; i < k.choices.size(); ++i) s += (i ? ", " : "") + k.choices[i];
      return s;
    }
  }
  return "";
}

namespace {

// A table cell: '|' escaped, so that no text breaks the markdown table.
std::string cell(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string need_text(const ScenarioKey& k) {
  switch (k.need) {
    case KeyNeed::required: return "required";
    case KeyNeed::optional: return "optional";
    case KeyNeed::conditional: return k.when;
  }
  return "";
}

}  // namespace

std::string scenario_keys_markdown() {
  std::string md =
      "# Scenario keys\n\n"
      "<!-- Generated by `thermodem keys` from the scenario reader's key table "
      "(libdem/scenario/scenario_keys.cpp); do not edit: regenerate with\n"
      "     build/bin/thermodem keys > docs/scenarios.md   (ctest scenario keys: the file is current) -->\n\n"
      "A scenario is one YAML map of the keys below, plain SI numbers, each key naming its unit "
      "(`box_side_m`, `alpha_mu_per_K`). The reader refuses any other key, a value of another type or out "
      "of its range, and a missing required key, with exit code 2 and a message naming the file, the "
      "dotted key path and what was expected. `--set KEY=VALUE` overrides a key (`sample.build.elements`, "
      "`stages[0].tensile.max_strain`) and is validated the same way.\n\n"
      "File names (`sample.load`, `materials.<phase>.file`, `stages[].schedule.file`) are relative to the "
      "folder of the file that names them (the scenario file; a material file's own folder for what it names), "
      "unless absolute. `<phase>` is `matrix` or `inclusion`; `stages[]` is any item of the `stages` list. "
      "The sections in parentheses are the other files the reader reads: a material file "
      "(`materials.<phase>.file`) and a schedule file (`thermodem branch`).\n";
  std::string section = "\x01";
  for (const ScenarioKey& k : scenario_keys()) {
    if (k.section != section) {
      section = k.section;
      md += "\n## " + (section.empty() ? std::string("top level") : "`" + section + "`") + "\n\n";
      md += "| key | type | unit | default | meaning |\n|---|---|---|---|---|\n";
    }
    std::string meaning = k.meaning;
    const std::string need = need_text(k);
    if (need != "optional") meaning = "(" + need + ") " + meaning;
    md += "| `" + k.key + "` | " + cell(scenario_key_type(k)) + " | " + cell(k.unit) + " | " + cell(k.default_text) +
          " | " + cell(meaning) + " |\n";
  }
  return md;
}

}  // namespace dem
