#!/usr/bin/env bash
# Renders the pictures in the README from the datasets in ../shared/data (after scripts/setup.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
L=./build/release/bin/lucent
D=${LUCENT_DATA_DIR:-../shared/data}
O=docs/images
mkdir -p "$O"
$L render "$D/ct_head_phantom_philips_1mm_dicom" -o "$O/ct-phantom-bone.png" --preset ct-bone --size 384x384
$L render "$D/ct_head_phantom_philips_1mm_dicom" -o "$O/ct-phantom-mip.png" --preset ct-mip --size 384x384
$L render "$D/ct_head_gantry_tilt_ge_dicom" -o "$O/ct-head-skin-bone.png" --preset ct-skin-bone --size 384x384 \
  --azimuth 30 2>/dev/null
$L render "$D/mri_t1_head_chris_nifti/chris_t1.nii.gz" -o "$O/mri-t1-head.png" --preset mr-t1-brain --view left \
  --size 384x384
$L render "$D/us_3d_spine_phantom_plus/SpinePhantomFreehandReconstructed.mha" -o "$O/us-spine-phantom.png" \
  --preset us-fetal --view left --zoom 1.5 --size 384x384
$L slice "$D/ct_head_gantry_tilt_ge_dicom" -o "$O/ct-head-axial.png" --plane axial --fraction 0.5 \
  --wl-preset brain --labels 2>/dev/null
$L render "$D/ct_head_gantry_tilt_ge_dicom" -o "$O/ct-head-planes.png" --planes-only --planes-window 80,40 \
  --azimuth 35 --elevation 25 --size 384x384 2>/dev/null
$L render "$D/ct_head_phantom_philips_1mm_dicom" -o out/turntable --preset ct-bone --size 192x192 --turntable 24 \
  --gif "$O/ct-phantom-turntable.gif"
# Path traced (--mode cinematic) beside the composite renders above.
$L render "$D/ct_head_phantom_philips_1mm_dicom" -o "$O/ct-phantom-cinematic.png" --preset ct-bone --size 384x384 \
  --mode cinematic --spp 256
$L render "$D/mri_t1_head_chris_nifti/chris_t1.nii.gz" -o "$O/mri-t1-cinematic.png" --preset mr-t1-brain --view left \
  --size 384x384 --mode cinematic --spp 256
$L render "$D/ct_head_phantom_philips_1mm_dicom" -o out/turntable-cinematic --preset ct-bone --size 192x192 \
  --turntable 24 --mode cinematic --spp 32 --filter-noise --gif "$O/ct-phantom-cinematic-turntable.gif"
$L phantom out/head-phantom.nii.gz >/dev/null
$L render out/head-phantom.nii.gz -o "$O/head-phantom.png" --preset ct-skin-bone --size 384x384
# Segmentations and overlays on the MNI template (no file shares the template's grid).
M="$D/mri_mni152_2009_template_nifti/MNI152_2009_template.nii.gz"
F="$D/mri_labels_fusion_mni"
$L slice "$M" -o "$O/mni-aal-axial.png" --plane axial --position 10 --segmentation "$F/aal.nii.gz" \
  --segment-colors "$F/aal.json" --segment-opacity 0.6 --labels
$L slice "$M" -o "$O/mni-spm-fused.png" --plane axial --position 56 --overlay "$F/spmMotor.nii.gz" \
  --overlay-range 3,8 --overlay-opacity 0.8 --labels
$L render "$M" -o "$O/mni-spm-3d.png" --preset mr-t1-brain --overlay "$F/spmMotor.nii.gz" --overlay-range 3,8 \
  --overlay-opacity 0.8 --view anterior --elevation 55 --zoom 1.35 --clip 0,0,52,0,0,-1 --size 384x384
$L slice "$M" -o "$O/mni-tissue-outline.png" --plane coronal --position 14 \
  --segmentation "$F/mni152_pveseg.nii.gz" --segment-opacity 0 --segment-outline --labels
# Freehand ultrasound: the tracked frames stacked as if parallel (the naive way), then
# reconstructed from their poses as PLUS does, then with speckle reduction; seen from the probe's
# side (below), the near field cropped away.
U="$D/us_freehand_spine_plus"
$L render "$U/SpinePhantomFreehand.igs.mha" -o "$O/us-naive-stack.png" --preset us-fetal --elevation 35 \
  --size 384x384
$L reconstruct "$U/SpinePhantomFreehand.igs.mha" -o out/spine-reconstructed.mha \
  --plus-config "$U/PlusDeviceSet_VolumeReconstructionOnly_SpinePhantom_NN_MEAN.xml" 2>/dev/null
for d in none median; do
  $L render out/spine-reconstructed.mha -o "$O/us-reconstructed-$d.png" --preset us-soft-tissue \
    --crop 0,146,0,105,34,104 --elevation -45 --zoom 1.6 --size 384x384 \
    $([ $d = none ] || echo --denoise $d)
done
# A few AAL regions in 3D (hippocampi, caudate, putamen, thalami) inside the template at 0.4.
$L render "$M" -o "$O/mni-aal-3d.png" --segmentation "$F/aal.nii.gz" \
  --segment-colors scripts/aal-deep-nuclei.json --show-segments 37,38,71,72,73,74,77,78 \
  --anatomy-opacity 0.4 --background 1,1,1 --view left --azimuth -50 --elevation 25 --zoom 1.5 \
  --size 512x512
# Two label maps at once: the tissue segmentation's white matter, translucent, around the same
# AAL nuclei (each --segment-colors and --show-segments goes with its --segmentation).
$L render "$M" -o "$O/mni-two-layers-3d.png" --segmentation "$F/mni152_pveseg.nii.gz" \
  --segment-colors scripts/white-matter.json --show-segments 3 --segmentation "$F/aal.nii.gz" \
  --segment-colors scripts/aal-deep-nuclei.json --show-segments 37,38,71,72,73,74,77,78 \
  --anatomy-opacity 0 --background 1,1,1 --view left --azimuth -50 --elevation 25 --zoom 1.5 \
  --size 512x512
# Virtual endoscopy in the sphenoid sinus of the head CT: one view, and a fly-through along the
# centre line `lucent centerline` finds (back of the sinus to its front).
H="$D/ct_head_gantry_tilt_ge_dicom"
$L centerline "$H" --from -5,-17,3 --to -10,-36,2 -o out/sphenoid.json 2>/dev/null
$L render "$H" --endoscopy --eye -6,-18,2 --look-at -8,-40,0 -o "$O/endoscopy.png" --size 384x384 \
  2>/dev/null
$L render "$H" --endoscopy --fly out/sphenoid.json --frames 40 --size 256x256 -o out/endoscopy-fly \
  --gif "$O/endoscopy-fly.gif" 2>/dev/null
# The viewer, laid out offscreen (needs the Qt 6 viewer, built by scripts/setup.sh).
# With a 20 mm MIP slab, a ruler, an angle and an ellipse ROI (a scene's measurements, axial
# slice 70 at z 764.21 mm) and the orientation marker.
mkdir -p out
cat > out/viewer-scene.json <<EOF
{"lucentScene": 1, "input": {"path": "$(realpath "$D/ct_head_phantom_philips_1mm_dicom")"},
 "measurements": [
  {"kind": "ruler", "view": "axial", "points": [[-71.5, 115.4, 764.21], [60.4, 115.4, 764.21]]},
  {"kind": "angle", "view": "axial",
   "points": [[13.1, 86.1, 764.21], [-3.65, 106.4, 764.21], [17.5, 141.6, 764.21]]},
  {"kind": "ellipse", "view": "axial", "points": [[11.2, 135.3, 764.21], [23.9, 147.9, 764.21]]}]}
EOF
$L view --scene out/viewer-scene.json --slab 20 --slab-mode mip --screenshot "$O/viewer.png" --size 1100x760
$L view "$M" --segmentation "$F/aal.nii.gz" --segment-colors "$F/aal.json" \
  --screenshot "$O/viewer-layers.png" --size 1200x850
$L view "$D/ct_head_gantry_tilt_ge_dicom" --eye 0,-42,4 --look-at 0,-22,-6 \
  --screenshot "$O/viewer-fly.png" --size 1200x850
# The viewer with the reconstructed spine phantom (holes filled), median-filtered, seen as in the
# renders above (the scene sets the preset, crop and view).
$L render out/spine-reconstructed.mha --preset us-soft-tissue --crop 0,146,0,105,34,104 \
  --elevation -45 --zoom 1.6 --denoise median -o out/spine-denoised.png \
  --save-scene out/spine-denoise.json 2>/dev/null
$L view --scene out/spine-denoise.json --screenshot "$O/viewer-denoise.png" --size 1200x850
echo "pictures written to $O"
