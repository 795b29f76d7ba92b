// Ground removal, Euclidean clustering, head-based sub-clustering and HOG validation (paper 3.1).
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "rgbd_people_tracking/detection/types.h"
#include "rgbd_people_tracking/detection/voxel_filter.h"

namespace rgbd_people_tracking
{
// Default HOG thresholds. OpenCV's default people detector scores the five people of
// five_people.pcd at -0.06 to 2.30 (down to -0.54 on the cloud subsampled to QQVGA) and the two
// other candidates (far, half-seen clusters) at -2.18 and below: -1.0 leaves a margin of about
// 0.5 to the people and 1.2 to the rest. PCL's SVM has its own scale: its reference run uses -1.5.
constexpr float kDefaultOpenCvHogThreshold = -1.0f;
constexpr float kDefaultPclSvmThreshold = -1.5f;
// Person evidence on one scale for both classifiers, for the tracker's start and update rules
// (tracker.h): (score - the classifier's reference threshold above) / scale, so 0 at that threshold
// and about 1 at a typical person, whatever the classifier and whatever publishing threshold the
// user set. The scale is the median margin of people over the reference threshold, measured on the
// real five_people.pcd and on the rendered tuning scene tuning_furniture.yaml (never on a scored one):
//   OpenCV: real 2.36, rendered 2.06 -> 2.0;  PCL SVM: real 1.58, rendered 0.59 -> 1.0 (between the
//   two: the SVM scores rendered people much lower than real ones).
// With these, the weakest real person of five_people.pcd is at 0.47 with either classifier, and
// furniture candidates (cabinets, coats, boxes) stay below 0 (OpenCV max -0.05, SVM max -0.01).
constexpr float kOpenCvHogEvidenceScale = 2.0f;
constexpr float kPclSvmEvidenceScale = 1.0f;
inline float personEvidence(double confidence, bool pcl_svm)
{
  return pcl_svm ? float((confidence - kDefaultPclSvmThreshold) / kPclSvmEvidenceScale)
                 : float((confidence - kDefaultOpenCvHogThreshold) / kOpenCvHogEvidenceScale);
}
// The classifier score at which personEvidence() gives `evidence`: 0 is the reference threshold.
inline double scoreAtEvidence(double evidence, bool pcl_svm)
{
  return pcl_svm ? kDefaultPclSvmThreshold + evidence * kPclSvmEvidenceScale
                 : kDefaultOpenCvHogThreshold + evidence * kOpenCvHogEvidenceScale;
}
// Width of a person's image box over its height (arms and gait included), when the person's
// points do not show it (partly hidden or cut by the image edge): narrower than a person seen whole
// (below), because a cluster that only looks narrow may be a person seen side-on.
constexpr float kPersonWidthToHeight = 0.25f;
// ... and of the box of a person seen whole: the median of the detector's boxes of people seen
// whole, 0.30 over the rendered tuning seeds, 0.30 to 0.35 on five_people.pcd. A track's predicted
// box (a person the detector did not give in that frame) takes it: 0.25 left a walking person's
// predicted box too narrow to match their box (IoU < 0.5) and counted it twice, a miss and a false
// positive.
constexpr float kSeenWholeWidthToHeight = 0.3f;

struct PeopleDetectorParams
{
  float voxel_size = 0.06f;             // of the input cloud (sets the ground refit and height-map bins)
  float ground_threshold = 0.12f;       // points closer than this to the floor are removed (m); PCL: 2 voxels
  bool refine_ground = true;            // refit the plane to the floor points of each frame (as PCL does)
  float max_ground_change_deg = 10.0f;  // a refit farther than this from the given plane is refused
  float max_ground_change_m = 0.2f;
  float cluster_tolerance = 0.12f;  // Euclidean clustering tolerance (m), about twice the voxel size
  int min_cluster_points = 30;      // at 0.06 m voxels
  // Smaller clusters, from this size, still join the merge of clusters close on the floor (PCL's,
  // in head-based sub-clustering): a far person comes in pieces a depth step apart (the Kinect's
  // step is 0.1-0.15 m at 6-7 m), legs and torso apart, each smaller than min_cluster_points. The
  // merged cluster needs min_cluster_points. Fewer than this is speckle. At most min_cluster_points.
  int min_fragment_points = 8;
  int max_cluster_points = 5000;
  float min_height = 1.3f, max_height = 2.3f;  // person height over the floor (m)
  float min_width = 0.1f, max_width = 8.0f;    // cluster width across the view (m)
  float heads_minimum_distance = 0.3f;         // closest two heads may be (m)
  // HOG score needed to be published: kDefaultOpenCvHogThreshold for OpenCV's detector; set
  // kDefaultPclSvmThreshold with a PCL svm_file (the scales differ).
  float confidence_threshold = kDefaultOpenCvHogThreshold;
  bool portrait = false;  // sensor mounted vertically (image rotated 90 degrees)
  std::string svm_file;   // PCL-format linear SVM yaml; empty: OpenCV's default people detector
  int histogram_bins_per_channel = 4;
  float max_feet_height = 0.35f;  // fully visible needs a cluster point this close to the floor (m)
  // A cluster without legs (nothing in its lowest 0.6 m wider than a pole) is only a person when
  // something hides its legs. When the floor just in front of its foot point is in plain view and
  // nothing nearer covers where its legs would be, nothing does: the cluster floats (coats on a
  // rack, a lamp on a stand) and is dropped. (A person behind another person is kept: the floor
  // shows in front of the nearer one, but the nearer one covers the legs.)
  bool reject_floating = true;
  // Clusters cut by the image's top border (people closer than about 2 m to a Kinect at 1.1 m)
  // become detections flagged `truncated` when their trunk passes truncated_person_check.h.
  bool detect_truncated = true;
  // Score a candidate whose lower part something nearer hides (a cabinet, a table; not a person
  // or pole standing across it) on the HOG blocks that show it (HogClassifier::scoreVisibleBlocks).
  bool occlusion_aware_hog = true;
  // Also score a candidate whose HOG window the image's left or right border cuts on the blocks
  // inside the image (those outside as neutral), and keep the better score: outside the image the
  // window holds the visible side mirrored or padding, which costs a person entering or leaving the
  // view its score when they are not left-right symmetric (walking side-on).
  bool border_aware_hog = true;
  // Also score a candidate that something nearer hides at its left or right side (a person half
  // behind another, or stepping out from behind a cabinet) on the blocks that show it, those of the
  // occluder as neutral, and keep the better score.
  bool side_occlusion_aware_hog = true;
  bool keep_rejected = false;  // also return candidates below the confidence threshold
};

// Why a detect() call found nothing, for the caller's (throttled) log message.
enum class DetectionStatus
{
  kOk,  // the input was usable (there may still be no people in it)
  kEmptyCloud,
  kNoFinitePoints,  // every point is NaN/inf or outside the depth range
  kNotOrganized,    // detectOrganized needs a width x height cloud
  kNoColour,        // the image (or the cloud's colour) is all black
  kImageMismatch,   // image missing, not CV_8UC3, or its size disagrees with the intrinsics
  kInvalidIntrinsics,
  kInvalidGround,
  kInvalidParameters,  // e.g. a voxel size that is not positive
};
const char* toString(DetectionStatus status);

struct DetectionReport
{
  DetectionStatus status = DetectionStatus::kOk;
  std::string reason;  // a sentence for the log; empty when status is kOk
  GroundPlane ground;  // the plane used (after the per-frame refit); feed it back to track the floor
  int input_points = 0, no_ground_points = 0, clusters = 0, candidates = 0;
  int floating = 0;  // person-sized clusters dropped by reject_floating
};

class HogClassifier;

class PeopleDetector
{
public:
  // Throws std::runtime_error naming the file when params.svm_file cannot be read.
  explicit PeopleDetector(const PeopleDetectorParams& params = PeopleDetectorParams());
  ~PeopleDetector();
  void setParams(const PeopleDetectorParams& params);  // may reload the classifier (may throw)
  const PeopleDetectorParams& params() const { return params_; }
  const HogClassifier& classifier() const { return *classifier_; }

  // `voxels`: the voxel-filtered cloud in the RGB camera's optical frame; `bgr`: the RGB image
  // (CV_8UC3, BGR) that `intrinsics` describes. Returns people above the threshold, best first.
  // Bad input returns no people and says why in `report`.
  std::vector<PersonDetection> detect(const Cloud& voxels, const cv::Mat& bgr, const CameraIntrinsics& intrinsics,
                                      const GroundPlane& ground, DetectionTimings* timings = nullptr,
                                      DetectionReport* report = nullptr) const;

  // Convenience for one organized XYZRGB cloud (e.g. a .pcd): voxelizes it with `voxel_params`
  // and takes the image from the cloud's own colours.
  std::vector<PersonDetection> detectOrganized(const Cloud& organized, const CameraIntrinsics& intrinsics,
                                               const GroundPlane& ground, const VoxelFilterParams& voxel_params,
                                               DetectionTimings* timings = nullptr,
                                               DetectionReport* report = nullptr) const;

private:
  PeopleDetectorParams params_;
  std::unique_ptr<HogClassifier> classifier_;
  // detectOrganized's, kept for its reusable scratch space (so one detector must not run
  // detectOrganized from two threads at once; detect() has no such state).
  mutable VoxelFilter voxel_filter_;
  mutable Cloud voxels_;
  mutable cv::Mat image_;
};

// The BGR image stored in an organized cloud's colours. Points without depth keep their colour
// (Kinect and depth_image_proc clouds carry it), so this is the full RGB frame.
cv::Mat imageFromOrganizedCloud(const Cloud& organized);
}  // namespace rgbd_people_tracking
