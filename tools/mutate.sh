#!/usr/bin/env bash
# Mutation check (docs/reliability.md): for each deliberate fault in the list below, builds the
# tests that must catch it against a copy of the sources carrying that fault alone, runs them, and
# prints one line per mutation ending in `killed` (a test failed) or `survived` (all passed).
# Exits 1 if any mutation survived, 2 if one no longer applies to the code or does not build.
#   tools/mutate.sh            every mutation (about 45 minutes on 2 cores, ccache helps)
#   tools/mutate.sh NAME...    only these
#   tools/mutate.sh --list     the mutations and the tests that must kill them
# Work folder: build-mutate/ (or $PRIMER_MUTATE_DIR).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"

work="${PRIMER_MUTATE_DIR:-$PRIMER_ROOT/build-mutate}"

# name | file | text to replace (must occur exactly once) | replacement | test target | Catch filter
# (target primer_python: the Python module, tested by pytest on the named test file; a filter
# ctest:NAME runs that ctest after building the targets, which may be several, space-separated)
read -r -d '' MUTATIONS <<'EOF' || true
no_output_transient|include/primer/governor/sensitivities.hpp|  detail::predictTransient(vc, gov, pd, ctrl, transient_rows);|  pd.T.setZero();|test_limits|[transient]
no_transient_sensitivity|include/primer/governor/transient_prediction.hpp|pd.dcds.row(i) -= pd.phiz.head(n).transpose();|(void)n;|test_limits|[transient]
no_taper|include/primer/governor/rate_limits.hpp|return P.impact_taper > 0 ? P.max_rate * std::clamp((1.0 - s_now) / P.impact_taper, 0.0, 1.0) : P.max_rate;|(void)s_now; return P.max_rate;|test_limits|[erg]
touchdown_leaves_box|include/primer/governor/primer_update.hpp|pd.sigma = pd.sigma.cwiseMin(P.max_offset).cwiseMax(-P.max_offset);  // back into the box|(void)0;|test_tick_corpus|[tick]
no_repulsion|include/primer/governor/navigation.hpp|if (ct < P.zeta) pd.rho +=|if (false) pd.rho +=|test_limits|[erg]
flip_sensitivity_exact|include/primer/governor/sensitivities.hpp|pd.dcds(i, j) = (pd.C1(k, i) - pd.C0(k, i)) / h;|pd.dcds(i, j) = -(pd.C1(k, i) - pd.C0(k, i)) / h;|test_limits|[erg]
flip_sensitivity_table|include/primer/governor/tabulated_prediction.hpp|pd.dcds(i, j) = gov.constraints.derivative(i, pd.v, pd.constraint_values, pd.dv, pd.grad_row);|pd.dcds(i, j) = -gov.constraints.derivative(i, pd.v, pd.constraint_values, pd.dv, pd.grad_row);|test_zero_dynamics_table|
transition_table_ignored|include/primer/governor/tabulated_prediction.hpp|    const bool transition = pd.hzd.outputs.transition.active((th - vc.theta_plus) / vc.phaseSpan());|    const bool transition = false;|test_zero_dynamics_table|Tabulated primer: during*
transition_not_continued|include/primer/hzd/virtual_constraints.hpp|    const double x = continued ? s - begin : std::max(0.0, s - begin);|    const double x = std::max(0.0, s - begin);|test_zero_dynamics_table|Zero-dynamics table: on a post-impact transition*
transition_table_stale|include/primer/hzd/zero_dynamics_table.hpp|return t ? own.continued && own.begin == t->begin && own.coeffs == t->coeffs : !own.continued;|return t ? own.continued : !own.continued;|test_zero_dynamics_table|Tabulated primer: during*
no_impact_prediction|include/primer/governor/prediction.hpp|if (!std::isfinite(P.impact_velocity_ratio)) return kEnd;|return kEnd;|test_limits|[prediction]
no_transition_prediction|include/primer/governor/sensitivities.hpp|detail::copyTransition(ctrl, pd.hzd);|pd.hzd.outputs.transition.end = -1;|test_limits|[prediction]
no_input_aware_accel|include/primer/governor/primer_update.hpp|rep.accel_bound = P.input_aware ?|rep.accel_bound = false ?|test_limits|[erg]
no_saturation|include/primer/model/input_limits.hpp|const double v = std::clamp(u(k), inputLower(m, k), inputUpper(m, k));|const double v = u(k);|test_limits|[limits]
no_circular_cone|include/primer/governor/constraints.hpp|if (layout_.nc < 3) return frictionPyramid(mu);|return frictionPyramid(mu);|test_limits|[cone]
no_slip_check|include/primer/sim/contact.hpp|if (ft > mu * fn + kTolerance) return Status::Slip;|(void)ft; (void)mu;|test_limits|[contact]
no_relief|include/primer/filters/contact_relief.hpp|    u_free(k) = T;
    ctrl.u(k) = T;|    (void)T;|test_limits|[relief]
no_dt_check|include/primer/control/primed_controller.hpp|if (!(dt > 0)) return fault(Status::InvalidArgument, th);|(void)0;|test_limits|[tick]
push_unconstrained|include/primer/sim/plant.hpp|  detail::choleskySolveInPlace(d.Lpp, rhs);|  rhs /= d.Lpp(0, 0) * d.Lpp(0, 0);|test_plant|[push]
sensor_no_delay|include/primer/sim/plant.hpp|x_ = (1 - frac_) * a + frac_ * b;|x_ = x; (void)a; (void)b;|test_plant|[sensor]
plant_ignored|include/primer/sim/biped_walker.hpp|: c_(c), plant_(plant ? plant : c.model), rl_(rl)|: c_(c), plant_(plant ? c.model : c.model), rl_(rl)|test_plant|[walker]
told_ignored|include/primer/sim/control_loop.hpp|    if (told) told(t, d_.primer.constraint_values);|    if (false) told(t, d_.primer.constraint_values);|test_plant|[told]
dart_no_relabel|include/primer/dart/biped_plant.hpp|dof_swapped_.push_back(dofIndex(m.coordinate_names[rl.perm[i]]));|dof_swapped_.push_back(dofIndex(m.coordinate_names[i]));|test_dart|[dart]
dart_thrust_world_axes|include/primer/dart/biped_plant.hpp|addExtForce(thrust * t.direction, t.at.point, true, true);|addExtForce(thrust * t.direction, t.at.point, false, true);|test_dart|[dart]
planar_unchecked|include/primer/model/urdf_loader.hpp|  detail::checkPlanar(m, *urdf, prepared.robot, opt.contact_link);|  (void)0;|test_urdf_import|[import]
console_uncaptured|include/primer/model/urdf_import.hpp|  console_bridge::useOutputHandler(&capture);|  (void)capture;|test_urdf_import|[import]
relabel_sign_ignored|include/primer/hzd/impact.hpp|    q_new(i) = rl.sign[i] * q(rl.perm[i]);|    q_new(i) = q(rl.perm[i]);|test_gait_design|[impact]
dart_sign_ignored|include/primer/dart/biped_plant.hpp|      sign_swapped_.push_back(rl.sign[i]);|      sign_swapped_.push_back(1.0);|test_dart|[dart]
relabel_unchecked_at_load|include/primer/hzd/gait.hpp|  if (!rc.ok())|  if (false)|test_gait|[relabel]
relabel_unchecked_at_design|include/primer/design/design_gait.hpp|  checkRelabeling(m, tmpl.relabeling, out.seed.q_minus, "the seed's q⁻ (both feet on the ground)");|  (void)0;|test_gait_design|[relabel]
relabel_check_at_q_only|include/primer/hzd/relabel_check.hpp|  s = relabelMismatch(m, d, rl, relabelProbe(m, q), tol, e2);|  (void)e2;|test_gait|[relabel]
design_not_grounded|include/primer/design/stance_ik.hpp|    for (int j : free) q(j) -= z * d.J(2, j) / n2;|    (void)n2;|test_gait_design|[walk]
design_friction_unbounded|include/primer/design/gait_candidate.hpp|      {"friction", "", r.max_friction_ratio, b.friction, true, 1},|      {"friction", "", 0.0, b.friction, true, 1},|test_gait_design|[walk]
yaml_unknown_keys|include/primer/design/problem_file.hpp|      if (!allowed.count(k)) {|      if (false) {|test_gait_design|[yaml]
builder_no_impact_ratio|include/primer/control/controller_builder.hpp|    pp.impact_velocity_ratio = impactVelocityRatio(m, g.vc, g.gains, g.dtheta_plus);|    (void)0;|test_controller_builder|[builder]
impact_friction_ignored|include/primer/control/controller_builder.hpp|  if (o.impact_friction && o.mu > 0 && m.stance == StanceKind::Planar) c.governor.impact = {true, g.relabeling.swing};|  (void)0;|test_impact_friction|[five_link]
touchdown_at_theta_minus|include/primer/governor/impact_friction.hpp|  double th = near(start) ? start : vc.theta_minus;|  double th = vc.theta_minus; (void)start; return th;|test_impact_friction|[impact]
impulse_velocity_error_dropped|include/primer/governor/impact_friction.hpp|    ws.zd.dq(k) += e(n + i);|    (void)0;|test_impact_friction|[impact]
touchdown_bound_ignored|include/primer/governor/primer_update.hpp|  if (gov.touchdown.enabled && projectTouchdown(|  if (false && projectTouchdown(|test_touchdown_bound|[five_link]
friction_floor_ignored|include/primer/sim/campaign_family.hpp|    return floored && mu_floor > 0 ? std::min(told, mu_floor) : told;|    return told; (void)floored;|test_campaign|
touchdown_phase_coordinate_dropped|include/primer/governor/touchdown_bound.hpp|    dz(i) = ws.model.J(2, k) - ws.model.J(2, m.qn) * vc.phase(k) / cn;|    dz(i) = ws.model.J(2, k); (void)cn;|test_touchdown_bound|[touchdown]
py_no_nan_check|python/src/bindings.hpp|  if (!v.allFinite()) throw|  if (false) throw|primer_python|test_errors.py
py_u_copied|python/src/bind_governor.cpp|[](const Controller& s) -> Eigen::Ref<const Eigen::VectorXd> { return s.d->u; }|[](const Controller& s) { return Eigen::VectorXd(s.d->u); }|primer_python|test_agreement.py
py_window_dropped|python/src/bind_governor.cpp|                                w.has_value()};|                                false};|primer_python|test_agreement.py
py_callback_error_swallowed|python/src/callbacks.hpp|  if (std::exception_ptr e = std::exchange(pendingCallbackError(), nullptr)) std::rethrow_exception(e);|  pendingCallbackError() = nullptr;|primer_python|test_callbacks.py
py_mu_function_ignored|python/src/walk_args.hpp|    if (schedule) return called(t);|    if (false) return called(t);|primer_python|test_callbacks.py
definition_not_inline|include/primer/control/controller_builder.hpp|PRIMER_INLINE std::vector<int> thrusterInputs(|std::vector<int> thrusterInputs(|primer_header_only_symbols primer_compiled|ctest:linkage
compiled_definitions_dropped|include/primer/control/controller_builder.hpp|#if PRIMER_DEFINITIONS|#if PRIMER_DEFINITIONS && !defined(PRIMER_SOURCE)|primer_header_only_symbols primer_compiled|ctest:linkage
custom_constraints_dropped|include/primer/control/controller_builder.hpp|    cs.add(k.name, k.function);|    (void)k;|test_controller_builder|[builder]
tick_gives_up|include/primer/control/primed_controller.hpp|      return d.status = Status::Held;|      return d.status = held;|test_faults|Faults: where the governor cannot predict*
held_sigma_moved|include/primer/control/primed_controller.hpp|      if (isFault(st)) held = st;  // σ is still the last tick's; its report says where|      if (isFault(st)) { held = st; d.primer.sigma *= 0.5; }|test_faults|Faults: where the governor cannot predict*
dead_thruster_thrusts|include/primer/sim/fault.hpp|  if (f.kind == Fault::Kind::ThrusterDead) u(f.input) = 0.0;|  if (f.kind == Fault::Kind::ThrusterDead) u(f.input) *= 1.0;|test_fault_injection|
frozen_sensor_moves|include/primer/sim/fault.hpp|  else xm = before;|  else xm = 0.5 * (xm + before);|test_fault_injection|
gave_up_unreported|include/primer/sim/control_loop.hpp|  if (!loop.faulting()) return {};|  if (true) return {};|test_fault_injection|
dart_detector_fcl|include/primer/dart/options.hpp|  DartDetector detector = DartDetector::Dart;|  DartDetector detector = DartDetector::Fcl;|test_dart|DART ground: the default detector*
dart_ground_fixed|include/primer/dart/ground.hpp|  tf.translation() = Eigen::Vector3d(o.ground_x, 0, o.ground_height - 0.5);|  tf.translation() = Eigen::Vector3d(0, 0, o.ground_height - 0.5);|test_dart|DART ground: the default detector*
unbounded_margin_violated|include/primer/design/gait_problem.hpp|    if (v == -std::numeric_limits<double>::infinity()) return -1.0;|    (void)0;|test_gait_design|A joint without limits*
ablation_ignored|include/primer/sim/campaign.hpp|    if (isToggled(method, "relief")) cfg.relief = false;|  (void)0;|test_campaign|ablated*
step_bounds_ignored|include/primer/governor/navigation.hpp|    repel(b.constraint, stepBoundValue(b, pd.constraint_values, pd.sigma), b.slope);|    (void)b;|test_step_bounds|[five_link]
step_bound_at_step_start|include/primer/governor/step_bounds.hpp|      b.worst = std::min(b.worst, aq(k));|      if (p == 0) b.worst = aq(k);|test_step_bounds|[step_bounds]
step_bound_offset_ignored|include/primer/governor/step_bounds.hpp|  return b.worst + values.offset(b.constraint) + b.slope.dot(sigma);|  return b.worst - values.offset(b.constraint) + b.slope.dot(sigma);|test_step_bounds|[step_bounds]
loop_curvature_dropped|include/primer/model/loop_closure.hpp|      w.gamma(row++) = r.dot(a) / n + (rd.squaredNorm() - er * er) / n;|      w.gamma(row++) = r.dot(a) / n; (void)er;|test_loops|[loops]
loop_coriolis_halved|include/primer/model/loop_closure.hpp|S(2) * wp.cross(u) + wr.cross(u);|wp.cross(u) + wr.cross(u);|test_loops|[loops]
loop_force_reversed|include/primer/model/stance.hpp|  a.noalias() += w.Y.lazyProduct(lam);|  a.noalias() -= w.Y.lazyProduct(lam);|test_loops|[loops]
mirror_spin_kept|include/primer/hzd/impact.hpp|    const Eigen::Vector3d w = -(M * w2), p = M * p2, v = M * v2;|    const Eigen::Vector3d w = M * w2, p = M * p2, v = M * v2;|test_loops|[harpy]
loop_joints_warned|include/primer/model/urdf_import.hpp|    for (const LoopClosure& l : m.loops)  // a dependent coordinate: its closure moves it|    for (const LoopClosure& l : std::vector<LoopClosure>{})|test_loops|[loops]
transmission_ignored|include/primer/model/urdf_loader.hpp|  transmissionActuation(p.robot, p.infinite);|  (void)0;|test_urdf_import|[import]
com_subtree_mass_dropped|include/primer/model/kinematics.hpp|    J.col(b.joint.q_index) += v * d.f[i](3) + w.cross(mc - d.f[i](3) * d.p[i]);|    J.col(b.joint.q_index) += v + w.cross(mc - d.f[i](3) * d.p[i]);|test_loops|[embedding]
com_bias_dropped|include/primer/model/kinematics.hpp|  return a / S(m.totalMass());|  (void)a; return Vec3<S>::Zero();|test_loops|[embedding]
theta_curvature_dropped|include/primer/hzd/template_embedding.hpp|  ed.bias(0) = gth * br + z * rho_quad / L2 - 2 * dth * dL / L;|  ed.bias(0) = gth * br + 0 * z * rho_quad / L2 - 2 * dth * dL / L;|test_loops|[embedding]
euler_rate_coupling_dropped|include/primer/hzd/template_embedding.hpp|    const Eigen::Vector3d bias = Einv * (dw - Edot_eta);|    const Eigen::Vector3d bias = Einv * (dw - 0 * Edot_eta);|test_loops|[embedding]
phase_chain_dropped|include/primer/hzd/task_space_law.hpp|  w.b = o.bias - ref.dyd * o.phi_bias - ref.ddyd * (o.dphi * o.dphi);|  w.b = o.bias - ref.dyd * o.phi_bias;|test_loops|[embedding]
thrust_not_projected|include/primer/hzd/thrust_map.hpp|    const double want = Fk.dot(dir), lower|    const double want = Fk.norm(), lower|test_loops|[embedding]
zero_pivot_missed|include/primer/model/condition_number.hpp|    if (!(std::abs(lu.matrixLU()(i, i)) > 0)|    if (false && !(std::abs(lu.matrixLU()(i, i)) > 0)|test_hzd|[rcond]
input_row_ignored|include/primer/hzd/task_space_law.hpp|  w.v.tail(k) = w.input_values;|  w.v.tail(k).setZero();|test_loops|[embedding]
transition_slope_reversed|include/primer/hzd/virtual_constraints.hpp|      coeffs(i, 1) = de_ds(i);|      coeffs(i, 1) = -de_ds(i);|test_loops|[embedding]
speed_loop_reversed|include/primer/hzd/template_thrust.hpp|  const Eigen::Vector3d dv = templateVelocity(g, ed.phi) - ed.dr;|  const Eigen::Vector3d dv = ed.dr - templateVelocity(g, ed.phi);|test_loops|[embedding]
lip_time_sign_lost|include/primer/hzd/template_gait.hpp|  return Eigen::Vector3d(sp.speed * std::cosh(ot), -sp.lateral * om * std::sinh(ot), 0);|  return Eigen::Vector3d(sp.speed * std::cosh(ot), sp.lateral * om * std::sinh(ot), 0);|test_loops|[embedding]
pitch_reference_dropped|include/primer/sim/template_walker.hpp|      ref_.yd(pitch_rows_[k]) = split_.angle(int(k));|      ref_.yd(pitch_rows_[k]) = 0 * split_.angle(int(k));|test_loops|[embedding]
heading_moment_reversed|include/primer/hzd/template_thrust.hpp|  moment = -yawInertia(m, d, pointPosition(d, m.contact)) * k|  moment = yawInertia(m, d, pointPosition(d, m.contact)) * k|test_loops|[embedding]
yaw_forces_dropped|include/primer/hzd/thrust_map.hpp|Fk = Fp + c * inPlane(up.cross(rho));|Fk = Fp + 0 * c * inPlane(up.cross(rho));|test_loops|[embedding]
touchdown_not_located|include/primer/sim/template_walker.hpp|    x_ = rk4Step(flow, t, x0_, hi);\n    t += hi;|    x_ = rk4Step(flow, t, x0_, dt);\n    t += dt;|test_loops|[embedding]
newton_step_reversed|include/primer/hzd/poincare.hpp|    z -= (J - Eigen::MatrixXd::Identity(z.size(), z.size())).fullPivLu().solve(res);|    z += (J - Eigen::MatrixXd::Identity(z.size(), z.size())).fullPivLu().solve(res);|test_loops|[poincare]
dart_pseudovector_lost|include/primer/dart/spatial_plant.hpp|    const Eigen::Vector3d w = parity_ * (M * f->getAngularVelocity());|    const Eigen::Vector3d w = M * f->getAngularVelocity();|test_dart_loops|[harpy]
dart_motor_sign_lost|include/primer/dart/spatial_plant.hpp|(s ? motor_sign_[k] : 1.0) * u_|1.0 * u_|test_dart_loops|[harpy]
dart_thrusters_not_swapped|include/primer/dart/spatial_plant.hpp|    const std::size_t a = s ? std::size_t(thruster_mirror_[t]) : t;|    const std::size_t a = t;|test_dart_loops|[harpy]
dart_touchdown_ignored|include/primer/dart/template_walker.hpp|        plant.switchStance();|        continue;|test_dart_loops|[harpy]
EOF

# Multi-line replacements are written with a literal newline inside the field; join them back.
mapfile -t LINES < <(python3 - "$MUTATIONS" <<'PY'
import sys
rows, cur = [], ""
for line in sys.argv[1].split("\n"):
    cur = line if not cur else cur + "\\n" + line
    if cur.count("|") >= 5:
        rows.append(cur)
        cur = ""
print("\n".join(rows))
PY
)

names=()
for row in "${LINES[@]}"; do names+=("${row%%|*}"); done

if [ "${1:-}" = "--list" ]; then
  for row in "${LINES[@]}"; do
    IFS='|' read -r name file _ _ target filter <<<"$row"
    printf '%-26s %-48s %s %s\n' "$name" "$file" "$target" "$filter"
  done
  exit 0
fi
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then sed -n '2,10p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0; fi
selected=("$@")
for s in "${selected[@]+"${selected[@]}"}"; do
  printf '%s\n' "${names[@]}" | grep -qx "$s" || { primer_log "no mutation named '$s' (try --list)"; exit 2; }
done

primer_install_packages
src="$work/src"
mkdir -p "$work"
rm -rf "$src"
mkdir -p "$src"
(cd "$PRIMER_ROOT" && git ls-files -z | xargs -0 cp --parents -t "$src")
launcher=()
command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$src" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DPRIMER_BUILD_EXAMPLES=OFF \
  "${launcher[@]+"${launcher[@]}"}" >"$work/configure.log" 2>&1 || { cat "$work/configure.log"; exit 2; }

apply() {  # apply FILE OLD NEW: replaces the one occurrence of OLD (with \n for newlines) in FILE
  python3 - "$1" "$2" "$3" <<'PY'
import sys
path, old, new = sys.argv[1], sys.argv[2].replace("\\n", "\n"), sys.argv[3].replace("\\n", "\n")
text = open(path).read()
n = text.count(old)
if n != 1:
    sys.exit(f"{path}: the mutated text occurs {n} times (expected once): {old!r}")
open(path, "w").write(text.replace(old, new))
PY
}

run_tests() {  # run_tests TARGET FILTER: the Catch2 binary, or pytest for the Python module
  if [[ "$2" == ctest:* ]]; then
    ctest --test-dir "$work/build" -R "^${2#ctest:}\$" --output-on-failure
  elif [ "$1" = primer_python ]; then
    PYTHONPATH="$work/build/python" PRIMER_PYTHON_REFERENCE="$work/build/python/python_reference" MPLBACKEND=Agg \
      "$python" -m pytest -q -p no:cacheprovider "$src/python/tests/$2"
  else
    "$work/build/tests/$1" ${2:+"$2"}
  fi
}
python="$(command -v /usr/bin/python3 || command -v python3)"

survived=0
broken=0
for row in "${LINES[@]}"; do
  IFS='|' read -r name file old new target filter <<<"$row"
  if [ "${#selected[@]}" -gt 0 ] && ! printf '%s\n' "${selected[@]}" | grep -qx "$name"; then continue; fi
  cp "$PRIMER_ROOT/$file" "$src/$file"
  if ! apply "$src/$file" "$old" "$new"; then
    echo "$name: no longer applies"
    broken=1
    continue
  fi
  log="$work/$name.log"
  if ! cmake --build "$work/build" -j"$(nproc)" --target $target $([ "$target" = primer_python ] && echo python_reference) \
      >"$log" 2>&1; then
    echo "$name: does not build (see $log)"
    broken=1
  elif run_tests "$target" "$filter" >>"$log" 2>&1; then
    echo "$name: survived ($target $filter)"
    survived=1
  else
    echo "$name: killed ($target $filter)"
  fi
  cp "$PRIMER_ROOT/$file" "$src/$file"
done
[ "$broken" -eq 0 ] || exit 2
[ "$survived" -eq 0 ] || exit 1
