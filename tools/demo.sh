#!/usr/bin/env bash
# The main job on a sample episode: install, build, then record -> import -> the paper's queries.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake -S . -B "${CRAMQ_BUILD_DIR:-build}" -G Ninja >/dev/null
cmake --build "${CRAMQ_BUILD_DIR:-build}" -j"$(nproc)" --target cramq >/dev/null
cramq="${CRAMQ_BUILD_DIR:-build}"/tools/cramq/cramq
out=${CRAMQ_DEMO_DIR:-"${CRAMQ_BUILD_DIR:-build}"/demo}
mkdir -p "$out"
echo "== cramq --version"
"$cramq" --version
echo "== cramq record: a simulated set-table episode"
"$cramq" record --scenario set-table --seed 1 -o "$out/set-table.cramlog"
"$cramq" info "$out/set-table.cramlog"
echo "== cramq record: a second episode, seed 2, with the paper's bug (the same cup placed twice)"
"$cramq" record --scenario set-table --seed 2 --bug same-object-twice -o "$out/set-table-bug.cramlog"
echo "== cramq import: both episodes into one database"
rm -f "$out/episodes.db"
"$cramq" import "$out/set-table.cramlog" "$out/set-table-bug.cramlog" -d "$out/episodes.db"

# -- the paper's four queries (datalog helper) --
# On the database the steps above imported, else on the recorded or sample logs (imported on the fly).
if [ -f "$out/episodes.db" ]; then
  query_input=("$out/episodes.db")
else
  mapfile -t query_input < <(ls "$out"/*.cramlog sample_logs/*.cramlog 2>/dev/null | head -n 1)
fi
if [ ${#query_input[@]} -gt 0 ]; then
  paper_queries=(
    'NavigatedToGrasp(nav, obj) :- TaskGoal(nav, Achieve(Loc(Robot, loc))), Subtask+(grasp, nav),
       TaskGoal(grasp, Achieve(ObjectInHand(obj))).
     NavigatedToGrasp.'
    'GraspedGreen(obj) :- Task(t), TaskGoal(t, Achieve(ObjectInHand(obj))), TaskOutcome(t, Done),
       TaskEnd(t, te), DesignatorValueAt(d, obj, te), DesignatorPropertyAt(d, Color(Green), te).
     GraspedGreen.'
    'UnachievedGoalError(o) :- TopLevel(tt), Task(task), Subtask(tt, task),
       TaskGoal(task, o), TaskEnd(tt, t), not Holds(o, t).
     UnachievedGoalError.'
    'RobotAtFailure(task, cls, p) :- TaskFailureDescription(task, e), FailureClass(e, cls),
       TaskEnd(task, t), Holds(Loc(Robot, p), t).
     RobotAtFailure.'
  )
  for q in "${paper_queries[@]}"; do
    echo "== cramq query ${query_input[0]} -e '$(echo "$q" | tr -s ' \n' ' ')'"
    "$cramq" query "${query_input[@]}" --no-lib -e "$q"
  done
fi
