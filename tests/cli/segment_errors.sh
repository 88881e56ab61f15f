# segment refuses bad input with exit 2 and a message that says what is wrong, and writes nothing:
# an empty folder, a file that is not an image, slices of different sizes, a threshold that
# leaves no solid, a volume that needs more memory than allowed, and HDF5 files of the wrong kind.
# A missing voxel size is a configuration error (exit 1).
source "$(dirname "$0")/lib.sh"
seg="$BIN/segment"
sample="$SRC/data_samples/sand_ct"
no_output() { [ ! -e "$1" ] && pass "$2: nothing written" || fail "$2: $1 was written"; }

mkdir empty
run "$seg" empty --voxel-size 40e-6 -o out/labels.h5
expect_rc 2 "empty folder"
expect_err "segment: folder 'empty' holds no slices (.tif, .tiff or .png files): it is empty" "empty folder message"
no_output out/labels.h5 "empty folder"

mkdir notes && echo "see the lab book" > notes/README.txt
run "$seg" notes --voxel-size 40e-6 -o out/labels.h5
expect_rc 2 "folder without slices"
expect_err "holds no slices (.tif, .tiff or .png files); its 1 other file is ignored" "folder without slices message"

mkdir text && cp "$sample/slices/slice_0000.tif" "$sample/slices/slice_0001.tif" text/
echo "this is not an image" > text/slice_0002.tif
run "$seg" text --voxel-size 40e-6 -o out/labels.h5
expect_rc 2 "text file named .tif"
expect_err "cannot read slice 'text/slice_0002.tif': not an image (its contents are not TIFF or PNG)" \
  "text file message"
no_output out/labels.h5 "text file"

# Slices of two sizes: the sample's 128 x 128 and a 32 x 32 scan from synth-ct.
run "$BIN/synth-ct" -q --set synth_ct.size=[32,32,8] --set synth_ct.grain_count=2 \
  --set synth_ct.mean_diameter=0.2e-3 -o small
expect_rc 0 "make a 32 x 32 scan"
mkdir mixed && cp "$sample"/slices/slice_000[0-4].tif mixed/ && cp small/slices/slice_0000.tif mixed/slice_0005.tif
run "$seg" mixed --voxel-size 40e-6 -o out/labels.h5
expect_rc 2 "slices of different sizes"
expect_err "slice 'mixed/slice_0005.tif' is 32 x 32 voxels but 'slice_0000.tif' is 128 x 128 (width x height): all slices must have the same size" \
  "different sizes message"
no_output out/labels.h5 "different sizes"

run "$seg" "$sample/slices" --voxel-size 40e-6 --set segment.threshold=value --set segment.threshold_value=1e9 \
  -o out/labels.h5
expect_rc 2 "all pore after thresholding"
expect_err "after thresholding (segment.threshold_value 1000000000) every voxel is pore: there are no grains to segment; the image's intensities span" \
  "all-pore message"
run "$seg" "$sample/slices" --voxel-size 40e-6 --set segment.threshold=value --set segment.threshold_value=-5 \
  -o out/labels.h5
expect_rc 2 "all solid after thresholding"
expect_err "every voxel is solid" "all-solid message"
no_output out/labels.h5 "thresholds"

# The memory check runs before the volume is read: 128^3 voxels need about 92 MB.
run "$seg" "$sample/slices" --voxel-size 40e-6 --set segment.memory_limit=50e6 -o out/labels.h5
expect_rc 2 "more memory than allowed"
expect_err "segment: the volume (128 x 128 x 128 voxels) needs about 92.3 MB, 50.0 MB allowed by segment.memory_limit; crop the volume" \
  "memory message with both figures"
no_output out/labels.h5 "memory"

run "$seg" "$sample/truth.h5" --voxel-size 40e-6 -o out/labels.h5
expect_rc 2 "a labels file as input"
expect_err "truth.h5: holds 'idem/labels' (an idem output), not a CT volume" "labels input message"

echo "not HDF5 at all" > fake.h5
run "$seg" fake.h5 --voxel-size 40e-6 -o out/labels.h5
expect_rc 2 "non-HDF5 .h5 input"
expect_err "cannot open 'fake.h5': not an HDF5 file" "non-HDF5 message"

run "$seg" no_such_folder --voxel-size 40e-6 -o out/labels.h5
expect_rc 2 "missing input"
expect_err "cannot open 'no_such_folder': no such file or folder" "missing input message"

run "$seg" "$sample/slices" -o out/labels.h5
expect_rc 1 "no voxel size"
expect_err "no voxel size for '$sample/slices': give it in metres with --voxel-size M" "no voxel size message"

run "$seg" "$sample/slices" --voxel-size 40e-6 --set segment.threshold=value -o out/labels.h5
expect_rc 1 "threshold: value without a value"
expect_err "is 'value' but segment.threshold_value is not given" "missing threshold_value message"

run "$seg" "$sample/slices" --voxel-size 40e-6 --set segment.conectivity=6 -o out/labels.h5
expect_rc 1 "misspelt key"
expect_err "did you mean 'connectivity'?" "misspelt key suggestion"
no_output out "any case"
finish
