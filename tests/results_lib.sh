# Sourced by the shell tests: results.jsonl lines without their measured (wall-clock) fields, sorted,
# for comparing two campaigns that must hold the same trials.
strip_measured() { sed -E 's/,"mean_plan_ms":[^,]*,"max_plan_ms":[^}]*\}$/}/' "$1" | sort; }
