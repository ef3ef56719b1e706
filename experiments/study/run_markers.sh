# The markers a study's run leaves, sourced by train_runs.sh and evaluate_runs.sh.
# evaluated OUT NAME: the run's evaluation (eval/NAME/evaluated, written last by
# evaluate_runs.sh) is of the budget in its done marker, so the run needs its checkpoint no more.
evaluated() {
  local e=$1/eval/$2/evaluated d=$1/runs/$2/done
  [[ -f $e && -f $d && $(cat "$e") == "$(cat "$d")" ]]
}
