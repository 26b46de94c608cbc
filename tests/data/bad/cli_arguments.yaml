# Command lines that must be refused with exit 2 and a message, leaving every file as it was.
# {base} is a transmission, {scenario} a scenario naming it, {torque} the table that scenario
# reads, {tmp} their folder (copies in a temporary folder: tests/test_bad_corpus.py).
- {id: csv-over-transmission, rule: 1, args: [modes, "{base}", --csv, "{base}"], expect: "refusing to write"}
- {id: csv-over-transmission-by-another-name, rule: 1, args: [modes, "{base}", --csv, "{tmp}/sub/../minimal.yaml"], expect: "the same file as"}
- {id: samples-over-scenario, rule: 1, args: [simulate, "{scenario}", --quiet, -o, "{scenario}"], expect: "refusing to write"}
- {id: samples-over-its-transmission, rule: 1, args: [simulate, "{scenario}", --quiet, -o, "{base}"], expect: "refusing to write"}
- {id: samples-over-its-table, rule: 1, args: [simulate, "{scenario}", --quiet, -o, "{torque}"], expect: "refusing to write"}
- {id: samples-and-plot-one-file, rule: 1, args: [simulate, "{scenario}", --quiet, -o, "{tmp}/x.png", --plot, "{tmp}/x.png"], expect: "named for two outputs"}
- {id: csv-into-missing-folder, rule: 7, args: [modes, "{base}", --csv, "{tmp}/no/such/folder/t.csv"], expect: "cannot write", hint: "folder exists"}
- {id: csv-onto-a-folder, rule: 7, args: [modes, "{base}", --csv, "{tmp}"], expect: "is a folder"}
- {id: speed-infinite, rule: 2, args: [campbell, "{base}", --speed, "0:inf"], expect: "finite speeds"}
- {id: speed-nan, rule: 2, args: [campbell, "{base}", --speed, "nan:3000"], expect: "finite speeds"}
- {id: module-infinite, rule: 2, args: [campbell, "{base}", --module, "inf"], expect: "not a finite number"}
- {id: module-nan, rule: 2, args: [campbell, "{base}", --module, "nan"], expect: "not a finite number"}
- {id: harmonics-a-billion, rule: 3, args: [campbell, "{base}", --harmonics, "1000000000"], expect: "mesh harmonics", hint: "--harmonics 4"}
- {id: harmonics-exponent, rule: 3, args: [campbell, "{base}", --harmonics, "1e9"], expect: "not a whole number"}
- {id: individual-planets-million-modal, rule: 3, args: [modal, "{many_planets}", --engage, B_ring, --planets, individual], expect: "coordinates, more than", hint: "--planets lumped"}
- {id: individual-planets-million-matrices, rule: 3, args: [matrices, "{many_planets}", --planets, individual], expect: "coordinates, more than"}
- {id: individual-planets-million-draw, rule: 3, args: [draw, "{many_planets}", --planets, individual, -o, "{tmp}/g.svg"], expect: "coordinates, more than"}
- {id: modes-too-many-elements, rule: 3, args: [modes, "{many_elements}"], expect: "clutch states", hint: "--state"}
- {id: simulate-a-preset, rule: 7, args: [simulate, ev-mst], expect: "is a transmission preset, not a scenario"}
- {id: simulate-a-transmission, rule: 7, args: [simulate, "{base}"], expect: "this is a transmission, not a scenario"}
- {id: modes-on-a-scenario, rule: 7, args: [modes, "{scenario}"], expect: "this is a scenario, not a transmission", hint: "plantrain simulate"}
- {id: modal-on-a-scenario, rule: 7, args: [modal, "{scenario}"], expect: "this is a scenario"}
- {id: validate-a-folder, rule: 7, args: [validate, "{tmp}"], expect: "is a folder"}
- {id: missing-file, rule: 7, args: [modes, "{tmp}/nothing.yaml"], expect: "cannot read the file"}
- {id: unknown-preset, rule: 7, args: [modes, ev-msd], expect: "neither a YAML file nor a preset", hint: "ev-mst"}
- {id: mode-shapes-over-transmission, rule: 1, args: [modal, "{base}", --engage, B_ring, --plot, "{tmp}/sub/../minimal.yaml"], expect: "give a picture file"}
- {id: mode-shapes-into-missing-folder, rule: 7, args: [modal, "{base}", --engage, B_ring, --plot, "{tmp}/none/m.png"], expect: "cannot write"}
