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
# The viewer, laid out offscreen (needs the Qt 6 viewer, built by scripts/setup.sh).
$L view "$D/ct_head_phantom_philips_1mm_dicom" --screenshot "$O/viewer.png" --size 1100x760
$L view "$M" --segmentation "$F/aal.nii.gz" --segment-colors "$F/aal.json" \
  --screenshot "$O/viewer-layers.png" --size 1200x850
echo "pictures written to $O"
