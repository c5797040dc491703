#include <humsynth/mjcf_export/anthropometry.h>

#include <cmath>

namespace humsynth::mjcf_export {
namespace {

// de Leva (1996), Table 4, males: mass % of body mass, centre of mass % of the segment length
// from the endpoint named first, radii of gyration % of the segment length (sagittal, transverse,
// longitudinal). Only the endpoint direction is adapted here, where ours runs the other way.
struct DeLevaRow {
  double mass_percent;
  double com_percent;
  double r_sagittal, r_transverse, r_longitudinal;
};
constexpr DeLevaRow kHeadFromVertexToC7{6.94, 50.02, 30.3, 31.5, 26.1};
constexpr DeLevaRow kUpperTrunkFromC7{15.96, 50.66, 50.5, 32.0, 46.5};         // C7 → xiphoid
constexpr DeLevaRow kMiddleTrunkFromXiphoid{16.33, 45.02, 48.2, 38.3, 46.8};   // → omphalion
constexpr DeLevaRow kLowerTrunkFromOmphalion{11.17, 61.15, 61.5, 55.1, 58.7};  // → mid hips
constexpr DeLevaRow kUpperArm{2.71, 57.72, 28.5, 26.9, 15.8};
constexpr DeLevaRow kForearm{1.62, 45.74, 27.6, 26.5, 12.1};
constexpr DeLevaRow kHandToFingertip{0.61, 36.24, 28.8, 23.5, 18.4};
constexpr DeLevaRow kThigh{14.16, 40.95, 32.9, 32.9, 14.9};
constexpr DeLevaRow kShankToAnkleCentre{4.33, 43.95, 25.1, 24.6, 10.2};
constexpr DeLevaRow kFootFromHeel{1.37, 44.15, 25.7, 24.5, 12.4};
// Table 4's lengths of the two trunk pieces the thorax is made of, mm.
constexpr double kUpperTrunkLength = 242.1;
constexpr double kMiddleTrunkLength = 215.5;

SegmentInertia FromRow(const DeLevaRow& row, bool com_from_distal) {
  return {row.mass_percent / 100.0,
          (com_from_distal ? 100.0 - row.com_percent : row.com_percent) / 100.0,
          row.r_sagittal / 100.0, row.r_transverse / 100.0, row.r_longitudinal / 100.0};
}

// Upper trunk above middle trunk as one segment from the omphalion (0) to C7 (1): masses add,
// the centre of mass is their weighted mean, and the moments about it follow from each piece's
// own moment plus m·d² (parallel axes) for the two axes across the segment.
SegmentInertia Thorax() {
  const double length = kUpperTrunkLength + kMiddleTrunkLength;
  const double a = kUpperTrunkLength / length;   // upper piece spans [1 − a, 1]
  const double b = kMiddleTrunkLength / length;  // middle piece spans [0, b]
  const DeLevaRow& u = kUpperTrunkFromC7;
  const DeLevaRow& m = kMiddleTrunkFromXiphoid;
  const double mu = u.mass_percent / 100.0, mm = m.mass_percent / 100.0;
  const double xu = 1.0 - a * u.com_percent / 100.0;
  const double xm = b * (1.0 - m.com_percent / 100.0);
  const double mass = mu + mm;
  const double com = (mu * xu + mm * xm) / mass;
  auto moment = [&](double ru, double rm, bool across) {
    double sum = mu * std::pow(a * ru / 100.0, 2) + mm * std::pow(b * rm / 100.0, 2);
    if (across) sum += mu * std::pow(xu - com, 2) + mm * std::pow(xm - com, 2);
    return std::sqrt(sum / mass);  // back to a radius, fraction of the combined length
  };
  return {mass, com, moment(u.r_sagittal, m.r_sagittal, true),
          moment(u.r_transverse, m.r_transverse, true),
          moment(u.r_longitudinal, m.r_longitudinal, false)};
}

}  // namespace

const SegmentInertia* DeLevaSegmentInertia(std::string_view segment) {
  static const SegmentInertia pelvis = FromRow(kLowerTrunkFromOmphalion, false);
  static const SegmentInertia thorax = Thorax();
  static const SegmentInertia head = FromRow(kHeadFromVertexToC7, true);  // ours: neck → top
  static const SegmentInertia upper_arm = FromRow(kUpperArm, false);
  static const SegmentInertia forearm = FromRow(kForearm, false);
  static const SegmentInertia hand = FromRow(kHandToFingertip, false);
  static const SegmentInertia thigh = FromRow(kThigh, false);
  static const SegmentInertia shank = FromRow(kShankToAnkleCentre, false);
  // The ankle sits above the heel, near the back of the foot: from-heel is kept as from-ankle.
  static const SegmentInertia foot = FromRow(kFootFromHeel, false);
  auto sided = [&](std::string_view base) {
    return segment.size() == base.size() + 2 && segment.substr(0, base.size()) == base &&
           segment[base.size()] == '_' && (segment.back() == 'l' || segment.back() == 'r');
  };
  if (segment == "pelvis") return &pelvis;
  if (segment == "thorax") return &thorax;
  if (segment == "head") return &head;
  if (sided("upper_arm")) return &upper_arm;
  if (sided("forearm")) return &forearm;
  if (sided("hand")) return &hand;
  if (sided("thigh")) return &thigh;
  if (sided("shank")) return &shank;
  if (sided("foot")) return &foot;
  return nullptr;
}

}  // namespace humsynth::mjcf_export
