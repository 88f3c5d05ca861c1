// The Euclidean distance from every pixel of a binary image to the nearest pixel of the other kind,
// exact within a band: what the noisy segmenter needs to move a boundary by a few pixels, at a
// fraction of the cost of two full transforms.
//
// For a pixel p of kind K (non-zero or zero), distanceToOtherKind(p) = min |p - q| over the pixels
// q of the other kind: cv::distanceTransform(DIST_L2, DIST_MASK_PRECISE) of the image for its
// non-zero pixels and of the inverted image for its zero pixels, merged. Pixels outside the image
// are of neither kind. Where that distance is at most band_px the value is the same float as
// OpenCV's (sqrt of the integer squared distance); where it is larger, or where the image has no
// pixel of the other kind, the value is sqrt(band_px^2 + 1), so that every value above band_px
// stands for "farther than band_px".
//
// The transform is separable, as Felzenszwalb and Huttenlocher's: per column the distance to the
// nearest pixel of each kind, capped at band_px + 1 (two sweeps); per row the minimum of
// dx^2 + column^2 over |dx| <= band_px. A pixel within the band has its nearest pixel within
// band_px in both axes, so the capped columns and the window find it.
// The cost grows with the band, not with the distances: about 0.2 ms for a 384 x 384 image and a
// band of 10 px on this project's 2-core machine, against 1 ms for each of OpenCV's transforms.
#pragma once

#include <opencv2/core.hpp>

namespace vilivo {

// binary: CV_8UC1, any size. band_px >= 1. Returns CV_32FC1 of the same size. A vector of
// columns or pixels at a time on every SIMD target (vilivo/core/simd.h): the same values on each.
cv::Mat distanceToOtherKind(const cv::Mat& binary, int band_px);

// After the pixels of `binary` inside `changed` were changed: brings `dist`, which was
// distanceToOtherKind(binary before the change, band_px), up to date, as if computed afresh. A
// value depends only on the pixels within band_px rows and columns of it, so only `changed`
// grown by band_px is computed again (from a crop grown by band_px more).
void refreshDistanceToOtherKind(const cv::Mat& binary, int band_px, const cv::Rect& changed, cv::Mat* dist);

}  // namespace vilivo
