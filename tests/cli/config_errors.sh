# Configuration errors exit 1 with a message naming the key, the file, the line and a fix.
source "$(dirname "$0")/lib.sh"
printf 'simulate:\n  end_time: 0.2\n  end_tmie: 0.3\n' > typo.yaml
run "$BIN/simulate" -c typo.yaml x.h5 -o run.h5
expect_rc 1 "misspelt key"
expect_err "simulate: unknown key 'simulate.end_tmie' (typo.yaml, line 3, column 3); did you mean 'end_time'?" \
  "misspelt key: key, file, line and suggestion"

printf 'simulte:\n  end_time: 0.2\n' > section.yaml
run "$BIN/simulate" -c section.yaml x.h5 -o run.h5
expect_rc 1 "misspelt section"
expect_err "did you mean 'simulate'?" "misspelt section suggestion"

printf 'synth_ct:\n  grain_count: many\n' > type.yaml
run "$BIN/synth-ct" -c type.yaml -o out
expect_rc 1 "wrong type"
expect_err "synth_ct.grain_count (type.yaml, line 2, column 16): expected a whole number, got 'many'" "wrong type message"

printf 'synth_ct:\n  voxel_size: -4e-5\n' > range.yaml
run "$BIN/synth-ct" -c range.yaml -o out
expect_rc 1 "out of range"
expect_err "value -4e-05 is out of range; allowed: > 0 m" "out-of-range message states the range"

run "$BIN/synth-ct" --set synth_ct.blur=9 -o out
expect_rc 1 "out of range via --set"
expect_err "synth_ct.blur (--set synth_ct.blur=9): value 9 is out of range; allowed: in [0, 5] voxels" "--set range message"

run "$BIN/synth-ct" --set synth_ct.bulr=1 -o out
expect_rc 1 "misspelt --set key"
expect_err "did you mean 'blur'?" "--set typo suggestion"

printf 'simulate:\n  end_time: [0.2\n' > syntax.yaml
run "$BIN/simulate" -c syntax.yaml x.h5 -o run.h5
expect_rc 1 "YAML syntax error"
expect_err "syntax.yaml, line 3" "syntax error line"

run "$BIN/simulate" -c missing.yaml x.h5 -o run.h5
expect_rc 2 "missing config file"
expect_err "no such file" "missing config file message"

# A YAML scene given as input is checked like a config file.
printf 'scene:\n  gravity: [0, 0, -9.81]\nsimulate:\n  output_intervall: 1e-3\n' > scene.yaml
run "$BIN/simulate" scene.yaml -o run.h5
expect_rc 1 "scene with a misspelt key"
expect_err "(scene.yaml, line 4, column 3); did you mean 'output_interval'?" "scene typo"

# Other tools' sections in a shared project config are accepted.
printf 'synth_ct:\n  seed: 2\nsimulate:\n  end_time: 0.1\n' > project.yaml
run "$BIN/synth-ct" -c project.yaml --print-config
expect_rc 0 "shared config with other tools' sections"
expect_out "seed: 2" "shared config value applied"
finish
