// Labelling aid for real footage (tests/data/pool_labels.csv): for each
// frame of a `dockbench pose --images` JSON-lines output, one PNG sheet with
// the frame (the detector's centres and names drawn) and an 8x crop around
// every detected blob with a one-pixel grid and the detected centre, so that
// a person can read each light's core centre and its identity and correct
// the proposal. Writes labels.csv pre-filled with the proposals
// (frame,id,u,v,source=proposed) for that person to edit.
//
//   label_sheet POSES.jsonl FRAMES_DIR OUT_DIR
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: label_sheet POSES.jsonl FRAMES_DIR OUT_DIR\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  fs::create_directories(argv[3]);
  std::ofstream csv(fs::path(argv[3]) / "labels.csv");
  csv << "frame,id,u,v,source\n";
  const int half = 12, scale = 8;
  std::string line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.contains("frame")) continue;
    const std::string frame = j["frame"];
    const cv::Mat image =
        cv::imread((fs::path(argv[2]) / frame).string(), cv::IMREAD_COLOR);
    if (image.empty()) {
      std::cerr << "label_sheet: cannot read " << frame << "\n";
      return 1;
    }
    struct Mark {
      std::string name;
      cv::Point2d p;
    };
    std::vector<Mark> marks;
    if (j.contains("lights"))
      for (const auto& l : j["lights"]) {
        marks.push_back(
            {std::to_string(l["id"].get<int>()), {l["pixel"][0], l["pixel"][1]}});
        csv << frame << "," << l["id"].get<int>() << "," << l["pixel"][0].get<double>()
            << "," << l["pixel"][1].get<double>() << ",proposed\n";
      }
    for (const auto& u : j["unmatched_blobs"])
      if (u.contains("pixel")) marks.push_back({"?", {u["pixel"][0], u["pixel"][1]}});
    cv::Mat overview = image.clone();
    for (const auto& m : marks) {
      cv::drawMarker(overview, m.p, cv::Scalar(0, 255, 0), cv::MARKER_CROSS, 10, 1);
      cv::putText(overview, m.name, cv::Point(m.p) + cv::Point(8, -8),
                  cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 2);
    }
    const int tile = (2 * half + 1) * scale;
    const int per_row = std::max(1, overview.cols / tile);
    const int rows = (static_cast<int>(marks.size()) + per_row - 1) / per_row;
    cv::Mat sheet(overview.rows + rows * (tile + 20), overview.cols, CV_8UC3,
                  cv::Scalar(40, 40, 40));
    overview.copyTo(sheet(cv::Rect(0, 0, overview.cols, overview.rows)));
    for (std::size_t k = 0; k < marks.size(); ++k) {
      const cv::Point c(cvRound(marks[k].p.x), cvRound(marks[k].p.y));
      const cv::Rect window =
          cv::Rect(c.x - half, c.y - half, 2 * half + 1, 2 * half + 1) &
          cv::Rect(0, 0, image.cols, image.rows);
      cv::Mat zoom;
      cv::resize(image(window), zoom, cv::Size(), scale, scale, cv::INTER_NEAREST);
      for (int g = 0; g <= window.width; ++g)
        cv::line(zoom, cv::Point(g * scale, 0), cv::Point(g * scale, zoom.rows),
                 cv::Scalar(60, 60, 60), 1);
      for (int g = 0; g <= window.height; ++g)
        cv::line(zoom, cv::Point(0, g * scale), cv::Point(zoom.cols, g * scale),
                 cv::Scalar(60, 60, 60), 1);
      // Pixel centres are at integer coordinates (OpenCV's convention).
      const cv::Point2d at((marks[k].p.x - window.x + 0.5) * scale,
                           (marks[k].p.y - window.y + 0.5) * scale);
      cv::drawMarker(zoom, at, cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 24, 1);
      const int x = static_cast<int>(k % per_row) * tile,
                y = overview.rows + static_cast<int>(k / per_row) * (tile + 20);
      zoom.copyTo(sheet(cv::Rect(x, y + 20, zoom.cols, zoom.rows)));
      std::ostringstream caption;
      caption << marks[k].name << " (" << window.x << "," << window.y << ") "
              << cvRound(marks[k].p.x) << "," << cvRound(marks[k].p.y);
      cv::putText(sheet, caption.str(), cv::Point(x + 4, y + 15),
                  cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255), 1);
    }
    cv::imwrite((fs::path(argv[3]) / (fs::path(frame).stem().string() + ".png")).string(),
                sheet);
  }
  return 0;
}
