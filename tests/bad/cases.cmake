# The bad-input corpus: one case per line group, read by CMakeLists.txt (bad_case, one CTest
# entry bad.<name> each). EXIT 1: a bad file (a missing file is a bad file); EXIT 2: misuse of
# the command line. TEXT: what the one stderr line must contain (the file, and the line and key
# where they apply). @BAD@ is this folder, @OUT@ the fresh out folder, @WORK@ the case's folder.

# --- scenario files (sortlast run) ------------------------------------------------------------
set(s @BAD@/scenario)
bad_case(scenario.missing EXIT 1 TEXT "scenario/no-such.toml: no such scenario file"
         ARGS run ${s}/no-such.toml --out @OUT@/r.json)
bad_case(scenario.directory EXIT 1 TEXT "bad/scenario: is a directory"
         ARGS run ${s} --out @OUT@/r.json)
bad_case(scenario.unreadable EXIT 1 TEXT "unreadable.toml: cannot read" SETUP unreadable
         ARGS run @WORK@/unreadable.toml --out @OUT@/r.json)
bad_case(scenario.empty EXIT 1 TEXT "empty.toml:1: scene: missing table [scene]"
         ARGS run ${s}/empty.toml --out @OUT@/r.json)
bad_case(scenario.truncated EXIT 1 TEXT "truncated.toml:3: "
         ARGS run ${s}/truncated.toml --out @OUT@/r.json)
bad_case(scenario.binary_garbage EXIT 1 TEXT "binary_garbage.toml:1: "
         ARGS run ${s}/binary_garbage.toml --out @OUT@/r.json)
bad_case(scenario.utf16 EXIT 1 TEXT "utf16.toml:1: "
         ARGS run ${s}/utf16.toml --out @OUT@/r.json)
bad_case(scenario.invalid_utf8 EXIT 1 TEXT "invalid_utf8.toml:2: "
         ARGS run ${s}/invalid_utf8.toml --out @OUT@/r.json)
bad_case(scenario.bom_then_bad_value EXIT 1 TEXT "bom_then_bad_value.toml:4: scene.views"
         ARGS run ${s}/bom_then_bad_value.toml --out @OUT@/r.json)
bad_case(scenario.duplicate_key EXIT 1 TEXT "duplicate_key.toml:5: "
         ARGS run ${s}/duplicate_key.toml --out @OUT@/r.json)
bad_case(scenario.scene_missing EXIT 1 TEXT "scene_missing.toml:1: scene: missing table [scene]"
         ARGS run ${s}/scene_missing.toml --out @OUT@/r.json)
bad_case(scenario.scene_not_table EXIT 1 TEXT "scene_not_table.toml:1: scene: expected a table"
         ARGS run ${s}/scene_not_table.toml --out @OUT@/r.json)
bad_case(scenario.unknown_key EXIT 1 TEXT "unknown_key.toml:4: scene.colour: unknown key"
         ARGS run ${s}/unknown_key.toml --out @OUT@/r.json)
bad_case(scenario.unknown_section EXIT 1 TEXT "unknown_section.toml:5: render: unknown key"
         ARGS run ${s}/unknown_section.toml --out @OUT@/r.json)
bad_case(scenario.views_wrong_type EXIT 1 TEXT "views_wrong_type.toml:4: scene.views: expected"
         ARGS run ${s}/views_wrong_type.toml --out @OUT@/r.json)
bad_case(scenario.views_zero EXIT 1 TEXT "views_zero.toml:4: scene.views: expected"
         ARGS run ${s}/views_zero.toml --out @OUT@/r.json)
bad_case(scenario.views_wraps_int EXIT 1 TEXT "views_wraps_int.toml:5: scene.views: "
         ARGS run ${s}/views_wraps_int.toml --out @OUT@/r.json)
bad_case(scenario.elevation_out_of_range EXIT 1
         TEXT "elevation_out_of_range.toml:4: scene.elevation_deg: expected"
         ARGS run ${s}/elevation_out_of_range.toml --out @OUT@/r.json)
bad_case(scenario.step_nan EXIT 1 TEXT "step_nan.toml:4: scene.step: expected"
         ARGS run ${s}/step_nan.toml --out @OUT@/r.json)
bad_case(scenario.pixel_size_inf EXIT 1 TEXT "pixel_size_inf.toml:4: scene.pixel_size: expected"
         ARGS run ${s}/pixel_size_inf.toml --out @OUT@/r.json)
bad_case(scenario.zoom_zero EXIT 1 TEXT "zoom_zero.toml:4: scene.zoom: expected a magnification"
         ARGS run ${s}/zoom_zero.toml --out @OUT@/r.json)
bad_case(scenario.zoom_with_pixel_size EXIT 1
         TEXT "zoom_with_pixel_size.toml:4: scene.zoom: expected no zoom beside a pixel_size"
         ARGS run ${s}/zoom_with_pixel_size.toml --out @OUT@/r.json)
bad_case(scenario.azimuth_nan EXIT 1 TEXT "azimuth_nan.toml:4: scene.azimuth_offset_deg: expected"
         ARGS run ${s}/azimuth_nan.toml --out @OUT@/r.json)
bad_case(scenario.screen_negative EXIT 1 TEXT "screen_negative.toml:3: scene.screen: expected"
         ARGS run ${s}/screen_negative.toml --out @OUT@/r.json)
bad_case(scenario.screen_wraps_int EXIT 1 TEXT "screen_wraps_int.toml:4: scene.screen: expected"
         ARGS run ${s}/screen_wraps_int.toml --out @OUT@/r.json)
bad_case(scenario.screen_huge EXIT 1
         TEXT "screen_huge.toml:7: run.n: screen 16384 x 16384 at n = 1024 needs about"
         ARGS run ${s}/screen_huge.toml --out @OUT@/r.json)
bad_case(scenario.size_negative EXIT 1 TEXT "size_negative.toml:3: scene.size: expected"
         ARGS run ${s}/size_negative.toml --out @OUT@/r.json)
bad_case(scenario.size_wraps_int EXIT 1 TEXT "size_wraps_int.toml:4: scene.size: expected"
         ARGS run ${s}/size_wraps_int.toml --out @OUT@/r.json)
bad_case(scenario.size_huge EXIT 1
         TEXT "size_huge.toml:4: scene.size: a 16384 x 16384 x 16384 phantom needs about"
         ARGS run ${s}/size_huge.toml --out @OUT@/r.json)
bad_case(scenario.volume_unknown EXIT 1 TEXT "volume_unknown.toml:2: scene.volume: 'teapot'"
         ARGS run ${s}/volume_unknown.toml --out @OUT@/r.json)
bad_case(scenario.tf_points_short EXIT 1
         TEXT "tf_points_short.toml:6: scene.transfer_function.points: expected"
         ARGS run ${s}/tf_points_short.toml --out @OUT@/r.json)
bad_case(scenario.tf_points_nan EXIT 1 TEXT "tf_points_nan.toml:6: scene.transfer_function.points"
         ARGS run ${s}/tf_points_nan.toml --out @OUT@/r.json)
bad_case(scenario.tf_preset_unknown EXIT 1
         TEXT "tf_preset_unknown.toml:4: scene.transfer_function: "
         ARGS run ${s}/tf_preset_unknown.toml --out @OUT@/r.json)
bad_case(scenario.raw_dims_negative EXIT 1 TEXT "raw_dims_negative.toml:7: scene.raw.dims: expected"
         ARGS run ${s}/raw_dims_negative.toml --out @OUT@/r.json)
bad_case(scenario.raw_type_unknown EXIT 1 TEXT "raw_type_unknown.toml:8: scene.raw.type: "
         ARGS run ${s}/raw_type_unknown.toml --out @OUT@/r.json)
bad_case(scenario.n_zero EXIT 1 TEXT "n_zero.toml:6: run.n: 0 is not in [1, 4096]"
         ARGS run ${s}/n_zero.toml --out @OUT@/r.json)
bad_case(scenario.n_wrong_type EXIT 1 TEXT "n_wrong_type.toml:6: run.n: expected"
         ARGS run ${s}/n_wrong_type.toml --out @OUT@/r.json)
bad_case(scenario.n_not_power_of_two EXIT 1
         TEXT "n_not_power_of_two.toml:6: run.n: 12 is not a power of two"
         ARGS run ${s}/n_not_power_of_two.toml --out @OUT@/r.json)
bad_case(scenario.n_beyond_platform EXIT 1
         TEXT "n_beyond_platform.toml:6: run.n: n = 2048 needs 2048 nodes"
         ARGS run ${s}/n_beyond_platform.toml --out @OUT@/r.json)
bad_case(scenario.methods_unknown EXIT 1 TEXT "methods_unknown.toml:7: run.methods: "
         ARGS run ${s}/methods_unknown.toml --out @OUT@/r.json)
bad_case(scenario.methods_wrong_type EXIT 1 TEXT "methods_wrong_type.toml:7: run.methods: expected"
         ARGS run ${s}/methods_wrong_type.toml --out @OUT@/r.json)
bad_case(scenario.platform_unknown EXIT 1
         TEXT "platform_unknown.toml:7: run.platform: platform 'no-such-cluster': no file"
         ARGS run ${s}/platform_unknown.toml --out @OUT@/r.json)
bad_case(scenario.model_unknown EXIT 1 TEXT "model_unknown.toml:7: run.model: "
         ARGS run ${s}/model_unknown.toml --out @OUT@/r.json)
bad_case(scenario.noise_bad EXIT 1 TEXT "noise_bad.toml:7: run.noise: expected"
         ARGS run ${s}/noise_bad.toml --out @OUT@/r.json)
bad_case(scenario.seeds_zero EXIT 1 TEXT "seeds_zero.toml:7: run.seeds: expected"
         ARGS run ${s}/seeds_zero.toml --out @OUT@/r.json)
bad_case(scenario.crosstraffic_wrong_type EXIT 1
         TEXT "crosstraffic_wrong_type.toml:7: run.crosstraffic: expected"
         ARGS run ${s}/crosstraffic_wrong_type.toml --out @OUT@/r.json)
bad_case(scenario.costs_missing EXIT 1 TEXT "no-such-costs.toml: no such calibration file"
         ARGS run ${s}/costs_missing.toml --out @OUT@/r.json)
bad_case(scenario.output_wrong_type EXIT 1 TEXT "output_wrong_type.toml:6: output.json: expected"
         ARGS run ${s}/output_wrong_type.toml --out @OUT@/r.json)

# --- volume files (sortlast render: the volume is read before anything is drawn) --------------
set(v @BAD@/volume)
foreach(c
    "nrrd_truncated_gzip|truncated.nrrd: "
    "nrrd_raw_short|nrrd_raw_short.nrrd: holds 100 bytes of voxel data"
    "nrrd_gzip_corrupt|nrrd_gzip_corrupt.nrrd: "
    "nrrd_sizes_overflow|nrrd_sizes_overflow.nrrd: sizes 2147483648 x 2147483648 x 2147483648"
    "nrrd_sizes_huge|nrrd_sizes_huge.nrrd: sizes 16384 x 16384 x 16384 of int16 voxels: reading it needs about"
    "nrrd_sizes_negative|nrrd_sizes_negative.nrrd: sizes"
    "nrrd_sizes_text|nrrd_sizes_text.nrrd: sizes 'two two two'"
    "nrrd_type_unknown|nrrd_type_unknown.nrrd: type 'complex'"
    "nrrd_dimension_2|nrrd_dimension_2.nrrd: dimension is 2"
    "nrrd_no_sizes|nrrd_no_sizes.nrrd: no 'sizes' field"
    "nrrd_spacings_nan|nrrd_spacings_nan.nrrd: spacings"
    "nrrd_spacings_negative|nrrd_spacings_negative.nrrd: spacings"
    "nrrd_encoding_unknown|nrrd_encoding_unknown.nrrd: encoding 'bzip2'"
    "nrrd_float_nan|nrrd_float_nan.nrrd: float32 voxel 0 is not finite"
    "nrrd_data_file_missing|no-such-data.raw: "
    "nrrd_data_file_directory|volume/.: cannot read NRRD data file: not a regular file (a directory)"
    "nrrd_not_nrrd|nrrd_garbage.nrrd: not a NRRD file"
    "nrrd_empty|nrrd_empty.nrrd: not a NRRD file"
    "nrrd_missing|no-such-volume.nrrd: cannot open volume file (no such file)"
    "nrrd_directory|dir.nrrd: cannot read volume file: not a regular file (a directory)"
    "nrrd_not_nrrd_data|eight.raw: not a NRRD file"
    "mha_dimsize_overflow|mha_dimsize_overflow.mha: DimSize 2147483648 x 2147483648 x 2147483648"
    "mha_dimsize_huge|mha_dimsize_huge.mha: DimSize 16384 x 16384 x 16384 of uint8 voxels: reading it needs about"
    "mha_dimsize_negative|mha_dimsize_negative.mha: DimSize"
    "mha_zlib_corrupt|mha_zlib_corrupt.mha: "
    "mha_type_unknown|mha_type_unknown.mha: "
    "mha_ndims_2|mha_ndims_2.mha: NDims is '2'"
    "mha_short|mha_short.mha: holds 10 bytes of voxel data"
    "mha_spacing_zero|mha_spacing_zero.mha: ElementSpacing"
    "mha_no_datafile|mha_no_datafile.mha: no ElementDataFile"
    "mhd_data_missing|no-such.raw: "
    "raw_size_mismatch|eight.raw: holds 8 bytes of voxel data"
    "raw_missing|no-such.raw: cannot open volume file (no such file)"
    "raw_huge|eight.raw: dims 16384 x 16384 x 16384 of uint16 voxels: reading it needs about"
    "raw_spacing_negative|raw_spacing_negative.toml:8: scene.raw.spacing: expected"
    "nifti_garbage|nifti_garbage.nii: not a readable NIfTI-1 or NIfTI-2 file"
    "nifti_4d|nifti_4d.nii: dim[4] = 5: expected one 3-D volume"
    "nifti_float64|nifti_float64.nii: datatype 64 (FLOAT64): expected uint8, uint16, int16 or float32"
    "nifti_truncated|nifti_truncated.nii: the header needs 240 bytes of voxels, but only 100 bytes follow it"
    "nifti_dims_huge|nifti_dims_huge.nii: dim 16384 x 16384 x 16384 of int16 voxels: reading it needs about"
    "nifti_missing|no-such.nii.gz: cannot open volume file (no such file)"
    "dicom_gap|dicom_gap: slice step 4.0000 mm between IM0711193 and IM0855598, but 2.0000 mm between most slices"
    "dicom_mixed|dicom_mixed: mixed series: Series Instance UID is 1.2.826.0.1.3680043.2.1125.1.1 in IM0000000 but 1.2.3.4 in other"
    "dicom_not_dicom|dicom_not_dicom/notes.txt: not a DICOM file DCMTK can read"
    "dicom_not_directory|nifti_4d.nii: cannot open DICOM series: expected a directory"
    "dicom_file_key|dicom_file_key.toml:5: scene.dicom.directory: missing")
  string(REPLACE "|" ";" c "${c}")
  list(GET c 0 name)
  list(GET c 1 text)
  bad_case(volume.${name} EXIT 1 TEXT "${text}"
           ARGS render ${v}/${name}.toml --png @OUT@/v.png)
endforeach()

# --- platform files (run.platform = a path; the platform is checked as the scenario is read) ---
foreach(c
    "bandwidth_negative|bandwidth_negative.plat.toml:9: network.bandwidth_Bps: expected a positive number"
    "latency_nan|latency_nan.plat.toml:10: network.latency_s: expected a positive number"
    "bandwidth_inf|bandwidth_inf.plat.toml:9: network.bandwidth_Bps: expected a positive number"
    "unknown_key|unknown_key.plat.toml:13: network.jumbo_frames: unknown key"
    "name_wrong_type|name_wrong_type.plat.toml:2: platform.name: expected a string"
    "unknown_table|unknown_table.plat.toml:14: switch: unknown key"
    "no_network|no_network.plat.toml: needs tables [platform] and [network]"
    "truncated|truncated.plat.toml:"
    "wrong_type|wrong_type.plat.toml:3: platform.max_nodes: expected a positive number"
    "max_nodes_wraps|max_nodes_wraps.plat.toml:3: platform.max_nodes: expected a whole number"
    "backbone_unknown|backbone_unknown.plat.toml:13: network.backbone: 'TOKEN-RING'"
    "topology_unknown|topology_unknown.plat.toml:15: topology.kind: "
    "bandwidth_range_bad|bandwidth_range_bad.plat.toml:11: network.bandwidth_range_Bps: expected [low, high], positive, low <= high")
  string(REPLACE "|" ";" c "${c}")
  list(GET c 0 name)
  list(GET c 1 text)
  bad_case(platform.${name} EXIT 1 TEXT "${text}"
           ARGS run @BAD@/platform/${name}.toml --out @OUT@/r.json)
endforeach()
bad_case(platform.xml_bandwidth_negative EXIT 1
         TEXT "bandwidth_negative.plat.toml:9: network.bandwidth_Bps: expected a positive number"
         ARGS platform-xml @BAD@/platform/bandwidth_negative.plat.toml --nodes 8 --out @OUT@/p.xml)
bad_case(platform.xml_missing EXIT 1 TEXT "no-such.toml"
         ARGS platform-xml @BAD@/platform/no-such.toml --nodes 8 --out @OUT@/p.xml)
bad_case(platform.flag_unknown_name EXIT 1 TEXT "platform 'no-such-cluster': no file"
         ARGS run @BAD@/costs/scenario.toml --platform no-such-cluster --out @OUT@/r.json)
bad_case(platform.flag_directory EXIT 1 TEXT "bad/platform: is a directory"
         ARGS run @BAD@/costs/scenario.toml --platform @BAD@/platform --out @OUT@/r.json)

# --- calibration files (--costs) ----------------------------------------------------------------
foreach(c
    "negative|negative.toml:2: costs.scan_per_pixel: expected seconds >= 0"
    "nan|nan.toml:2: costs.scan_per_pixel: expected seconds >= 0"
    "unknown_key|unknown_key.toml:14: costs.magic_per_pixel: unknown cost parameter"
    "wrong_type|wrong_type.toml:3: costs.copy_per_pixel: expected seconds >= 0"
    "missing_costs|missing_costs.toml: missing table [costs]"
    "missing_one|missing_one.toml:1: costs.over_per_pixel: missing"
    "bounds_reversed|bounds_reversed.toml:2: bounds.over_per_pixel: expected [low, high] in seconds, >= 0, low <= high"
    "bounds_unknown|bounds_unknown.toml:2: bounds.zlib_compress_per_byte: not a fitted cost parameter"
    "truncated|truncated.toml:")
  string(REPLACE "|" ";" c "${c}")
  list(GET c 0 name)
  list(GET c 1 text)
  bad_case(costs.${name} EXIT 1 TEXT "${text}"
           ARGS run @BAD@/costs/scenario.toml --costs @BAD@/costs/${name}.toml --out @OUT@/r.json)
endforeach()
# a missing file is a bad file (exit 1), not a misuse of the flag
bad_case(costs.missing EXIT 1 TEXT "costs/no-such.toml: no such calibration file"
         ARGS run @BAD@/costs/scenario.toml --costs @BAD@/costs/no-such.toml --out @OUT@/r.json)
bad_case(costs.directory EXIT 1 TEXT "bad/costs: is a directory"
         ARGS run @BAD@/costs/scenario.toml --costs @BAD@/costs --out @OUT@/r.json)

# --- reference tables (table2 --reference) ------------------------------------------------------
foreach(c
    "part_nan|part_nan.toml:6: rows.BSLMBRC.fin: expected milliseconds >= 0"
    "part_negative|part_negative.toml:6: rows.BSLMBRC.com: expected milliseconds >= 0"
    "part_inf|part_inf.toml:6: rows.BSLMBRC.fin: expected milliseconds >= 0"
    "part_missing|part_missing.toml:6: rows.BSLMBRC.all: expected milliseconds >= 0"
    "part_unknown|part_unknown.toml:6: rows.BSLMBRC.tot: unknown key"
    "method_unknown|method_unknown.toml:6: rows.XYZZY: "
    "scenario_missing|scenario_missing.toml:1: scenario: missing"
    "other_scenario|other_scenario.toml:2: n: the reference is for n = 64"
    "n_wrong_type|n_wrong_type.toml:2: n: expected"
    "n_huge_float|n_huge_float.toml:2: n: expected"
    "unknown_key|unknown_key.toml:3: paper: unknown key"
    "rows_empty|rows_empty.toml:4: rows: missing table of method rows"
    "scenario_not_found|no-such-scenario.toml: no such scenario file"
    "truncated|truncated.toml:5: ")
  string(REPLACE "|" ";" c "${c}")
  list(GET c 0 name)
  list(GET c 1 text)
  bad_case(reference.${name} EXIT 1 TEXT "${text}"
           ARGS table2 --reference @BAD@/reference/${name}.toml --out @OUT@/r.json)
endforeach()
bad_case(reference.missing EXIT 1 TEXT "reference/no-such.toml: no such reference file"
         ARGS table2 --reference @BAD@/reference/no-such.toml --out @OUT@/r.json)
bad_case(reference.calibrate_part_nan EXIT 1 TEXT "part_nan.toml:6: rows.BSLMBRC.fin: expected"
         ARGS calibrate @BAD@/reference/part_nan.toml --rows BS --out @OUT@/c.toml)
bad_case(reference.accuracy_part_nan EXIT 1 TEXT "part_nan.toml:6: rows.BSLMBRC.fin: expected"
         ARGS accuracy @BAD@/reference/scenario.toml --reference @BAD@/reference/part_nan.toml
              --out @OUT@/a.json)
bad_case(reference.accuracy_other_scenario EXIT 1
         TEXT "other_scenario.toml:2: n: the reference is for n = 64"
         ARGS accuracy @BAD@/reference/scenario.toml --reference @BAD@/reference/other_scenario.toml
              --out @OUT@/a.json)
bad_case(reference.calibrate_other_scenario EXIT 1
         TEXT "other_scenario.toml:2: n: the reference is for n = 64"
         ARGS calibrate @BAD@/reference/other_scenario.toml --rows BS --out @OUT@/c.toml)

# --- results files (calibrate --from) -----------------------------------------------------------
foreach(c
    "truncated.json|truncated.json: not JSON"
    "scenario_missing.json|scenario_missing.json: scenario: missing"
    "cases_empty.json|cases_empty.json: cases: missing or empty"
    "part_negative.json|part_negative.json: cases[0].breakdown_ms.syn: expected a finite number"
    "part_overflow.json|part_overflow.json: "
    "n_wrong_type.json|n_wrong_type.json: cases[0]: expected method, n and breakdown_ms"
    "n_wraps_int.json|n_wraps_int.json: cases[0].n: "
    "method_twice.json|method_twice.json: cases[1].method: BS appears twice"
    "views_wrong_type.json|views_wrong_type.json: cases[0].views: expected the number of views"
    "not_object.json|not_object.json: scenario: missing"
    "garbage.json|garbage.json: not JSON"
    "dir.json|dir.json: is a directory"
    "no-such.json|no-such.json: no such results file")
  string(REPLACE "|" ";" c "${c}")
  list(GET c 0 file)
  list(GET c 1 text)
  string(REGEX REPLACE "[.-]" "_" name "${file}")
  string(REGEX REPLACE "_json$" "" name "${name}")
  bad_case(results.${name} EXIT 1 TEXT "${text}"
           ARGS calibrate --from @BAD@/results/${file} --rows BS --out @OUT@/c.toml)
endforeach()

# --- sweep files, files to --resume, shards to merge ---------------------------------------------
foreach(c
    "unknown_key|unknown_key.toml:4: grid.\"network.jumbo\": point 0"
    "empty_list|empty_list.toml:4: grid.\"n\": empty list"
    "range_zero_points|range_zero_points.toml:4: grid.\"network.latency_s\": points = 0"
    "range_points_huge_float|range_points_huge_float.toml:4: grid.\"network.latency_s\": a range needs"
    "log_range_negative|log_range_negative.toml:4: grid.\"network.bandwidth_Bps\": a log range"
    "n_impossible|n_impossible.toml:4: "
    "latency_negative|latency_negative.toml:4: "
    "cost_unknown|cost_unknown.toml:4: grid.\"costs.magic_per_pixel\": unknown cost constant"
    "combine_unknown|combine_unknown.toml:3: sweep.combine: "
    "sweep_missing|sweep_missing.toml:1: sweep: missing table [sweep]"
    "scenario_missing|scenario_missing.toml:2: sweep.scenario: @BAD@/sweep/no-such-base.toml: no such scenario file"
    "truncated|truncated.toml:4: "
    "method_unknown|method_unknown.toml:4: ")
  string(REPLACE "|" ";" c "${c}")
  list(GET c 0 name)
  list(GET c 1 text)
  bad_case(sweep.${name} EXIT 1 TEXT "${text}"
           ARGS sweep @BAD@/sweep/${name}.toml --out @OUT@/s.jsonl --quiet)
endforeach()
foreach(c
    "resume_damaged|resume_damaged.jsonl:2: not a JSON record"
    "resume_other_sweep|resume_other_sweep.jsonl: written by another sweep or scenario file"
    "resume_not_sweep|resume_not_sweep.jsonl:1: not a sortlast sweep file"
    "resume_point_twice|resume_point_twice.jsonl:3: point 0 appears twice"
    "resume_empty|resume_empty.jsonl: empty sweep file")
  string(REPLACE "|" ";" c "${c}")
  list(GET c 0 name)
  list(GET c 1 text)
  bad_case(sweep.${name} EXIT 1 TEXT "${text}" SEED_OUT @BAD@/sweep/${name}.jsonl
           ARGS sweep @BAD@/sweep/good.toml --resume --out @OUT@/${name}.jsonl --quiet)
endforeach()
bad_case(sweep.merge_other_version EXIT 1
         TEXT "merge_b_other_version.jsonl: code_version \"ba9876543210\" differs"
         ARGS merge --out @OUT@/m.jsonl @BAD@/sweep/merge_a.jsonl
              @BAD@/sweep/merge_b_other_version.jsonl)
bad_case(sweep.merge_no_shard EXIT 1 TEXT "merge_no_shard.jsonl: header has no shard K/N"
         ARGS merge --out @OUT@/m.jsonl @BAD@/sweep/merge_no_shard.jsonl)
bad_case(sweep.merge_wrong_point EXIT 1
         TEXT "merge_wrong_point.jsonl: point 2 does not belong to shard 2/2"
         ARGS merge --out @OUT@/m.jsonl @BAD@/sweep/merge_a.jsonl @BAD@/sweep/merge_wrong_point.jsonl)
bad_case(sweep.merge_missing_shard EXIT 1 TEXT "merge: 2 of 4 points present"
         ARGS merge --out @OUT@/m.jsonl @BAD@/sweep/merge_a.jsonl)
bad_case(sweep.merge_missing_file EXIT 1 TEXT "no-such.jsonl: no such sweep results file"
         ARGS merge --out @OUT@/m.jsonl @BAD@/sweep/no-such.jsonl)

# --- misuse of the command line (exit 2, one line naming the flag) ---------------------------------
set(ok @BAD@/costs/scenario.toml)
foreach(c
    "run_no_scenario|scenario is required|run"
    "run_jobs_zero|--jobs|run;${ok};--jobs;0"
    "run_jobs_fraction|--jobs|run;${ok};--jobs;1.5"
    "run_model_unknown|--model|run;${ok};--model;CM99"
    "run_noise_bad|--noise|run;${ok};--noise;maybe"
    "run_seeds_zero|--seeds|run;${ok};--seeds;0"
    "run_unknown_flag|--fast|run;${ok};--fast"
    "run_two_scenarios|${ok}|run;${ok};${ok}"
    "sweep_shard_bad|--shard|sweep;@BAD@/sweep/good.toml;--shard;3/2"
    "sweep_shard_text|--shard|sweep;@BAD@/sweep/good.toml;--shard;half"
    "calibrate_no_rows|--rows|calibrate;@BAD@/reference/part_nan.toml"
    "calibrate_both_inputs|--from|calibrate;@BAD@/reference/part_nan.toml;--from;x.json;--rows;BS"
    "calibrate_bootstrap_negative|--bootstrap|calibrate;@BAD@/reference/part_nan.toml;--rows;BS;--bootstrap;-1"
    "demo_n_not_power_of_two|--n|demo;--n;6"
    "demo_width_zero|--width|demo;--width;0"
    "demo_n_huge|--n|demo;--n;1073741824"
    "demo_memory|--n: screen 16384 x 16384 at n = 1024 needs about 4.0 TiB of subimages|demo;--width;16384;--height;16384;--n;1024"
    "demo_width_huge|--width|demo;--width;99999999999"
    "timeline_n_text|--n|timeline;${ok};--n;many"
    "render_view_negative|--view|render;${ok};--view;-1"
    "render_n_memory|--n: screen 16384 x 16384 at n = 1024 needs about|render;@BAD@/scenario/screen_16384.toml;--n;1024;--png;@OUT@/r.png"
    "timeline_n_memory|--n: screen 16384 x 16384 at n = 1024 needs about|timeline;@BAD@/scenario/screen_16384.toml;--n;1024;--json;@OUT@/t.json"
    "sparsity_n_memory|--n: screen 16384 x 16384 at n = 512 needs about|sparsity;@BAD@/scenario/screen_16384.toml;--n;512;--json;@OUT@/s.json"
    "case_n_too_large|--n|case;${ok};--method;BS;--n;5000;--view;0;--out;@OUT@/c.json"
    "merge_no_out|--out|merge;@BAD@/sweep/merge_a.jsonl"
    "unknown_subcommand|unknown subcommand 'simulate'|simulate;${ok}")
  string(REPLACE "|" ";" c "${c}")
  list(GET c 0 name)
  list(GET c 1 text)
  list(SUBLIST c 2 -1 args)
  bad_case(flags.${name} EXIT 2 TEXT "${text}" ARGS ${args})
endforeach()

# --- calibrate-host: a scene it cannot composite with binary swap ----------------------------
bad_case(calibrate_host.no_power_of_two EXIT 1
         TEXT "calibrate_host_no_power_of_two.toml: run.n has no power of two >= 2"
         ARGS calibrate-host --scenario ${s}/calibrate_host_no_power_of_two.toml --out @OUT@/h.toml)

# --- [run.hosts] and run.compute on SimGrid XML platforms --------------------------------------
foreach(c
    "hosts_toml_platform|hosts_toml_platform.toml:9: run.hosts: only for a SimGrid XML platform"
    "hosts_unknown|hosts_unknown.toml:9: run.hosts: host 'c-9' is not in"
    "hosts_match_none|hosts_match_none.toml:9: run.hosts: match 'z-.*' selects none of the hosts"
    "hosts_bad_regex|hosts_bad_regex.toml:9: run.hosts: match 'a-([': not a regular expression"
    "hosts_both|hosts_both.toml:9: run.hosts.match: expected either names"
    "hosts_too_few|hosts_too_few.toml:7: run.n: n = 8 needs 8 nodes, platform two-cabinets has 2"
    "compute_unknown|compute_unknown.toml:9: run.compute: expected \"calibration\""
    "compute_no_speed|compute_no_speed.toml:9: run.compute: \"host-speed\" needs a SimGrid XML platform")
  string(REPLACE "|" ";" c "${c}")
  list(GET c 0 name)
  list(GET c 1 text)
  bad_case(scenario.${name} EXIT 1 TEXT "${text}" ARGS run ${s}/${name}.toml --out @OUT@/r.json)
endforeach()

# --- [[expect]] and sortlast check ---------------------------------------------------------------
bad_case(scenario.expect_unknown_key EXIT 1 TEXT "expect_unknown_key.toml:8: expect[1].bogus: unknown key"
         ARGS check ${s}/expect_unknown_key.toml --junit @OUT@/j.xml)
bad_case(scenario.expect_rank_no_n EXIT 1 TEXT "expect_rank_no_n.toml:6: expect[1].n: missing"
         ARGS check ${s}/expect_rank_no_n.toml --junit @OUT@/j.xml)
bad_case(check.no_expectations EXIT 1 TEXT "check_no_expectations.toml: no [[expect]] entries to check"
         ARGS check ${s}/check_no_expectations.toml --junit @OUT@/j.xml)

# --- near misses get a suggestion; another case is the same name -------------------------------
bad_case(scenario.method_near_miss EXIT 1
         TEXT "method_near_miss.toml:8: run.methods: unknown method 'BSLMRBC': did you mean BSLMBRC? expected"
         ARGS run ${s}/method_near_miss.toml --out @OUT@/r.json)
bad_case(platform.flag_near_miss EXIT 1
         TEXT "platform 'myrinet200': did you mean myrinet2000? no file"
         ARGS run @BAD@/costs/scenario.toml --platform myrinet200 --out @OUT@/r.json)
bad_case(scenario.key_near_miss EXIT 1
         TEXT "key_near_miss.toml:7: run.procesors_per_node: unknown key: did you mean processors_per_node?"
         ARGS run ${s}/key_near_miss.toml --out @OUT@/r.json)
bad_case(platform.key_near_miss EXIT 1
         TEXT "key_near_miss.plat.toml:13: network.latency: unknown key: did you mean latency_s?"
         ARGS run @BAD@/platform/key_near_miss.toml --out @OUT@/r.json)
bad_case(scenario.tf_preset_near_miss EXIT 1
         TEXT "tf_preset_near_miss.toml:4: scene.transfer_function: unknown transfer function preset 'ct-bones': did you mean ct-bone? expected one of"
         ARGS run ${s}/tf_preset_near_miss.toml --out @OUT@/r.json)
bad_case(scenario.volume_near_miss EXIT 1
         TEXT "volume_near_miss.toml:2: scene.volume: 'nifty' is not belly, skull, belly-v2, skull-v2, belly-v3, skull-v3, cube, blobs, torus, slab, dense, raw, nrrd, metaimage, nifti or dicom: did you mean nifti?"
         ARGS run ${s}/volume_near_miss.toml --out @OUT@/r.json)
bad_case(scenario.network_values_unknown EXIT 1
         TEXT "network_values_unknown.toml:7: run.network_values: expected \"auto\""
         ARGS run ${s}/network_values_unknown.toml --out @OUT@/r.json)
bad_case(cli.network_values_unknown EXIT 2 TEXT "--network-values: measured not in {fitted,datasheet}"
         ARGS run ${s}/network_values_unknown.toml --network-values measured --out @OUT@/r.json)
bad_case(scenario.methods_n_refused EXIT 1
         TEXT "methods_n_refused.toml:6: run.methods: n = 48: binary swap needs n = 2^s processors (s >= 0), got n = 48; at n = 48 these schedules run: 23swap, directsend, tree, radixk8x6"
         ARGS run ${s}/methods_n_refused.toml --out @OUT@/r.json)

# --- sortlast summarize: a sweep's results, nothing else -------------------------------------
bad_case(summarize.results_not_sweep EXIT 1 TEXT "cases_empty.json:1: not a sweep's results"
         ARGS summarize @BAD@/results/cases_empty.json)
bad_case(summarize.missing EXIT 1 TEXT "no-such.jsonl: cannot read the sweep results"
         ARGS summarize @BAD@/sweep/no-such.jsonl)
bad_case(summarize.pair_unknown EXIT 1 TEXT "--pair BS,BSLMRBC: the sweep has no method BS (it has )"
         ARGS summarize @BAD@/sweep/merge_a.jsonl --pair BS,BSLMRBC)

# --- --volume and --transfer-function: the scenario on another volume or preset -------------
bad_case(cli.volume_missing EXIT 1 TEXT "--volume @BAD@/no-such.nii.gz: no such file"
         ARGS run ${s}/../../../scenarios/ci-check-table2.toml --volume @BAD@/no-such.nii.gz --out @OUT@/r.json)
bad_case(cli.volume_kind EXIT 1 TEXT "--volume skul: expected a phantom"
         ARGS render ${s}/../../../scenarios/ci-check-table2.toml --volume skul --png @OUT@/r.png)
bad_case(cli.volume_near_miss EXIT 1 TEXT "or a DICOM series' directory (a raw volume needs a scenario's [scene.raw]): did you mean skull?"
         ARGS timeline ${s}/../../../scenarios/ci-check-table2.toml --volume skul --n 8)
bad_case(cli.transfer_function_near_miss EXIT 1
         TEXT "--transfer-function ct-bones: unknown transfer function preset 'ct-bones': did you mean ct-bone?"
         ARGS table2 --transfer-function ct-bones --out @OUT@/r.json)
bad_case(scenario.volume_file_missing_hint EXIT 1
         TEXT "no-such-volume.nrrd: cannot open volume file (no such file): tools/get-ct.sh makes a real head CT"
         ARGS run @BAD@/volume/nrrd_missing.toml --out @OUT@/r.json)
bad_case(cli.timeline_n_refused EXIT 1
         TEXT "method BS, n = 12: binary swap needs n = 2^s processors (s >= 0), got n = 12; at n = 12 these schedules run: 23swap, directsend, tree, radixk4x3"
         ARGS timeline ${s}/../../../scenarios/ci-check-table2.toml --n 12 --method BS)
