#!/usr/bin/env bash
# Every JSON file segcrush writes, in every kind of run (each method, a
# breakage run, a 2D field run, a failed run, an interrupted and a resumed
# run, workprec, a sweep), parses with a strict parser: no NaN or Infinity
# (non-finite values are null, named in "notes").
set -u
. "$(dirname "$0")/shlib.sh" "$1"
bi="$cases/thesis/parity_bi.yaml"
q=(--quiet)
for m in heun erk imex bdf; do
  extra=()
  [ $m != heun ] && extra=(--set solver.rtol=1e-5)
  "$bin" run "$bi" --out run_$m --set solver.method=$m --set time.t_end=0.2 "${extra[@]}" "${q[@]}"
done
"$bin" run "$cases/thesis/quad_breakage.yaml" --out run_breakage --set time.t_end=0.2 "${q[@]}"
"$bin" run "$cases/thesis/shearbox/h.yaml" --out run_field --set time.t_end=0.5 --set output.field=true "${q[@]}"
# a failed run: the state's speeds grow past heun's step
"$bin" run "$bi" --out run_failed --set params.D=0 --set flux.pressure=off --set solver.dt=0.25 \
  --set time.output_dt=0.25 --set time.t_end=10 --set 'initial.phi=[0.5001, 0.4999]' "${q[@]}" 2> /dev/null
# interrupted, then resumed
"$bin" run "$bi" --out run_term --set time.t_end=80 --checkpoint-every 5 "${q[@]}" &
pid=$!
for _ in $(seq 1 500); do [ -f run_term/checkpoint.nc ] && break; sleep 0.02; done
kill -TERM $pid
wait $pid
cp -r run_term run_interrupted
"$bin" resume run_term "${q[@]}"
"$bin" workprec "$bi" --out run_workprec --methods erk,bdf --tols 1e-3,1e-4 --repeats 1 --set time.t_end=0.2 "${q[@]}" 2> /dev/null
printf 'name: js\nscene: %s\nvary:\n  params.D: [0.1, 0.2]\n' "$bi" > sw.yaml
"$bin" sweep sw.yaml --out run_sweep --set time.t_end=0.1 "${q[@]}"
"$bin" run "$cases/laws/diffusion_expression.yaml" --out run_Dlaw --set time.t_end=0.1 "${q[@]}"
$py - <<'PY'
import json, pathlib, sys
def strict(x): raise ValueError("non-finite number " + x)
files = sorted(pathlib.Path(".").rglob("*.json"))
kinds = {p.parts[0] for p in files}
bad = 0
for p in files:
    try:
        json.loads(p.read_text(), parse_constant=strict)
    except Exception as e:
        print("FAIL: %s: %s" % (p, e)); bad += 1
want = {"run_heun", "run_erk", "run_imex", "run_bdf", "run_breakage", "run_field", "run_failed", "run_interrupted",
        "run_term", "run_workprec", "run_sweep", "run_Dlaw"}
for k in sorted(want - kinds):
    print("FAIL: %s wrote no JSON" % k); bad += 1
status = {k: json.load(open(k + "/summary.json"))["status"] for k in ("run_failed", "run_interrupted", "run_term")}
if status != {"run_failed": "failed", "run_interrupted": "interrupted", "run_term": "completed"}:
    print("FAIL: statuses", status); bad += 1
# params.D given as a law is its text (the number D is 0 then and no run uses it); a number stays a number
D = {k: json.load(open(k + "/summary.json"))["params"]["D"] for k in ("run_Dlaw", "run_heun")}
if D["run_Dlaw"] != "k*gamma_dot*dbar^2" or not isinstance(D["run_heun"], float):
    print("FAIL: params.D", D); bad += 1
print("json_test: %d passed, %d failed" % (len(files) + 3 - bad, bad))
sys.exit(1 if bad else 0)
PY
