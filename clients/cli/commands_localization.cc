// signature add, train, classify, classifier: semantic localization from
// images (SeLoViS).

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "clients/cli/cli.h"
#include "hyselam/v1/localization_service.grpc.pb.h"

namespace hyselam::cli {
namespace {

bool ParsePose(const std::string& text, v1::Pose2D* pose) {
  std::vector<std::string> parts = absl::StrSplit(text, ',');
  if (parts.size() != 3) {
    std::cerr << "error: --pose must be X,Y,YAW, not '" << text << "'\n";
    return false;
  }
  double x, y, yaw;
  if (!ParseDouble(parts[0], "--pose X", &x) || !ParseDouble(parts[1], "--pose Y", &y) ||
      !ParseDouble(parts[2], "--pose YAW", &yaw)) {
    return false;
  }
  pose->set_x(x);
  pose->set_y(y);
  pose->set_yaw(yaw);
  return true;
}

std::string Named(const std::string& name, const std::string& id) {
  return name.empty() ? id : name + " (" + id + ")";
}

int SignatureAdd(Cli& cli, const Args& args) {
  v1::AddSignatureRequest request;
  request.set_map(args.positional[0]);
  const std::optional<std::string> pose = args.Option("pose");
  if (!pose.has_value()) {
    std::cerr << "error: --pose X,Y,YAW is required: the signature is stored on the place "
                 "the pose is in\n";
    return kUsage;
  }
  if (!ParsePose(*pose, request.mutable_pose())) return kUsage;
  if (!ReadFile(args.positional[1], request.mutable_image())) return kFailed;
  if (auto robot = args.Option("robot")) request.set_robot(*robot);
  request.set_keep_image(args.Flag("keep-image"));
  auto stub = v1::LocalizationService::NewStub(cli.channel());
  v1::AddSignatureResponse response;
  grpc::Status status = stub->AddSignature(cli.Context(60).get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
  } else {
    const v1::VisualSignature& s = response.signature();
    std::cout << s.id() << " on " << s.place_id() << ": " << s.features_size() << " "
              << s.descriptor_kind() << " features" << (s.has_image() ? ", image kept" : "")
              << "\n";
  }
  return kOk;
}

void PrintClassifier(const v1::ClassifierInfo& info) {
  std::cout << absl::StrFormat(
      "%s classifier (%s) over %d places from %d signatures\n"
      "  held out %d: accuracy %.1f%%, Brier score %.3f, expected calibration error %.3f\n"
      "  cross-validated accuracy %.1f%%, C %g",
      info.kernel(), info.descriptor_kind(), info.classes(), info.samples(),
      info.holdout_samples(), 100 * info.holdout_accuracy(), info.brier_score(),
      info.expected_calibration_error(), 100 * info.cross_validation_accuracy(),
      info.svm_c());
  if (info.kernel() == "rbf") {
    std::cout << absl::StrFormat(", gamma %g, %d support vectors", info.rbf_gamma(),
                                 info.support_vectors());
  }
  std::cout << absl::StrFormat(", trained in %.1f s\n", info.training_seconds());
  for (const v1::ClassifierPlace& place : info.places()) {
    if (place.skipped()) {
      std::cout << absl::StrFormat("  skipped %s: only %d signatures\n",
                                   Named(place.name(), place.place_id()), place.signatures());
    } else {
      std::cout << absl::StrFormat("  %-40s %4d signatures, held-out accuracy %.0f%%\n",
                                   Named(place.name(), place.place_id()), place.signatures(),
                                   100 * place.holdout_accuracy());
    }
  }
  if (info.unusable_signatures() > 0) {
    std::cout << "  " << info.unusable_signatures()
              << " signatures unusable (deleted places, or another descriptor and no image)\n";
  }
}

int Train(Cli& cli, const Args& args) {
  v1::TrainRequest request;
  request.set_map(args.positional[0]);
  if (auto kernel = args.Option("kernel")) {
    if (*kernel != "linear" && *kernel != "rbf") {
      std::cerr << "error: --kernel must be linear or rbf, not '" << *kernel << "'\n";
      return kUsage;
    }
    request.set_kernel(*kernel);
  }
  auto stub = v1::LocalizationService::NewStub(cli.channel());
  auto context = cli.Context(3600);
  auto reader = stub->Train(context.get(), request);
  ProgressBar bar;
  v1::TrainResponse message;
  std::optional<v1::ClassifierInfo> info;
  while (reader->Read(&message)) {
    if (message.has_progress()) {
      bar.Update(message.progress().stage(), message.progress().percent());
    } else if (message.has_result()) {
      info = message.result();
    }
  }
  bar.Done();
  grpc::Status status = reader->Finish();
  if (!status.ok()) return cli.Fail(status);
  if (!info.has_value()) return cli.Fail("the server sent no result");
  if (cli.json()) cli.PrintJson(*info);
  else PrintClassifier(*info);
  return kOk;
}

int Classify(Cli& cli, const Args& args) {
  v1::ClassifyRequest request;
  request.set_map(args.positional[0]);
  if (!ReadFile(args.positional[1], request.mutable_image())) return kFailed;
  if (auto robot = args.Option("robot")) request.set_robot(*robot);
  if (auto yaw = args.Option("yaw")) {
    double value;
    if (!ParseDouble(*yaw, "--yaw", &value)) return kUsage;
    request.set_has_yaw(true);
    request.set_yaw(value);
  }
  // When the image was taken, in seconds since 1970 (replaying a log): the
  // robot's filter moves by the time between its frames.
  if (auto taken = args.Option("taken")) {
    double seconds;
    if (!ParseDouble(*taken, "--taken", &seconds)) return kUsage;
    const double whole = std::floor(seconds);
    request.mutable_taken()->set_seconds(static_cast<int64_t>(whole));
    request.mutable_taken()->set_nanos(static_cast<int32_t>(std::round((seconds - whole) * 1e9)) %
                                       1'000'000'000);
  }
  auto stub = v1::LocalizationService::NewStub(cli.channel());
  v1::ClassifyResponse response;
  grpc::Status status = stub->Classify(cli.Context(60).get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) {
    cli.PrintJson(response);
    return kOk;
  }
  for (const v1::PlaceProbability& p : response.ranked()) {
    std::cout << absl::StrFormat("%6.3f  %s\n", p.probability(), Named(p.name(), p.place_id()));
  }
  if (response.has_belief()) {
    const v1::Belief& b = response.belief();
    std::cout << absl::StrFormat("filtered: %s (%.3f)", Named(b.name(), b.place_id()),
                                 b.probability());
    if (!b.pose_place_id().empty()) std::cout << "; the pose is in " << b.pose_place_id();
    if (b.lost()) {
      std::cout << "; LOST: the image disagrees with the pose for " << b.disagreeing_frames()
                << " frames";
    }
    std::cout << "\n";
  }
  return kOk;
}

int ClassifierShow(Cli& cli, const Args& args) {
  v1::GetClassifierRequest request;
  request.set_map(args.positional[0]);
  auto stub = v1::LocalizationService::NewStub(cli.channel());
  v1::GetClassifierResponse response;
  grpc::Status status = stub->GetClassifier(cli.Context().get(), request, &response);
  if (!status.ok()) return cli.Fail(status);
  if (cli.json()) cli.PrintJson(response);
  else PrintClassifier(response.info());
  return kOk;
}

const RegisterCommand kCommands[] = {
    RegisterCommand({"signature add", "MAP IMAGE --pose X,Y,YAW [--robot ROBOT] [--keep-image]",
                     "store a visual signature (PNG/JPEG) on the place the pose is in", 2, 2,
                     {"pose", "robot"}, {"keep-image"}, SignatureAdd}),
    RegisterCommand({"train", "MAP [--kernel linear|rbf]",
                     "train the map's place classifier on its signatures", 1, 1, {"kernel"},
                     {}, Train}),
    RegisterCommand({"classify", "MAP IMAGE [--robot ROBOT] [--yaw YAW] [--taken SECONDS]",
                     "which place an image shows; with a robot, its filtered belief", 2, 2,
                     {"robot", "yaw", "taken"}, {}, Classify}),
    RegisterCommand({"classifier", "MAP", "the map's trained classifier", 1, 1, {}, {},
                     ClassifierShow}),
};

}  // namespace
}  // namespace hyselam::cli
