#include "explora/render/gl_view.h"

#include <gtest/gtest.h>

#include "tiny_trial.h"

namespace explora::render {
namespace {

using namespace test_support;

class GlViewTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    db_ = new std::string(temp_path("gl.db"));
    write_tiny_trial(*db_);
  }
  static void TearDownTestSuite() {
    remove_db(*db_);
    delete db_;
  }
  void SetUp() override {
    store_ = Store::open(*db_, OpenMode::kReadOnly);
    trial_ = TrialFrames::load(*store_, kTinyTrialId);
  }
  static std::string* db_;
  std::unique_ptr<Store> store_;
  std::unique_ptr<TrialFrames> trial_;
};
std::string* GlViewTest::db_ = nullptr;

struct Counts {
  int wall = 0, free = 0, unknown = 0, occupied = 0;
};

// wall pixels are kGlWallColour darkened by a factor in [0.6, 1]
bool is_wall(unsigned p) {
  const Rgb w = Rgb::hex(kGlWallColour);
  const double r = ((p >> 16) & 0xff) / 255.0, g = ((p >> 8) & 0xff) / 255.0, b = (p & 0xff) / 255.0;
  const double k = r / w.r;
  return k > 0.6 && k < 1.02 && std::abs(g - k * w.g) < 0.03 && std::abs(b - k * w.b) < 0.03;
}

Counts count(cairo_surface_t* image, const Style& s) {
  Counts c;
  auto hex = [](const Rgb& x) {
    return static_cast<unsigned>(std::lround(x.r * 255)) << 16 | static_cast<unsigned>(std::lround(x.g * 255)) << 8 |
           static_cast<unsigned>(std::lround(x.b * 255));
  };
  const int w = cairo_image_surface_get_width(image), h = cairo_image_surface_get_height(image);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const unsigned p = pixel(image, x, y);
      c.wall += is_wall(p);
      c.free += colour_distance(p, hex(s.free)) <= 2;
      c.unknown += colour_distance(p, hex(s.unknown)) <= 2;
      c.occupied += colour_distance(p, hex(s.occupied)) <= 2;
    }
  return c;
}

void expect_walls_and_floor(cairo_surface_t* image) {
  const int n = cairo_image_surface_get_width(image) * cairo_image_surface_get_height(image);
  const Counts c = count(image, default_style());
  EXPECT_GT(c.wall, n / 50) << "wall pixels";
  EXPECT_GT(c.free, n / 50) << "free floor pixels";
  EXPECT_GT(c.unknown, n / 50) << "unknown floor pixels";
  EXPECT_EQ(pixel(image, 1, 1), kGlSkyColour) << "sky in the top-left corner";
}

TEST_F(GlViewTest, OsmesaShowsWallsAndFloorInTheirColours) {
  GlView view(*trial_, 320, 240, GlBackend::kOsmesa);
  expect_walls_and_floor(view.render_image(trial_->frame(9), GlCamera{}));
  // the follow camera looks over the robot: mostly floor and walls, robot colour visible
  GlCamera follow;
  follow.mode = GlCamera::Mode::kFollow;
  cairo_surface_t* image = view.render_image(trial_->frame(5), follow);
  int robot = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) robot += colour_distance(pixel(image, x, y), 0x1f77b4) <= 2;
  EXPECT_GT(robot, 100);
}

TEST_F(GlViewTest, TransparentWallsLetTheFloorThrough) {
  GlOptions options;
  options.transparent_walls = true;
  GlView opaque(*trial_, 200, 150, GlBackend::kOsmesa);
  const int opaque_walls = count(opaque.render_image(trial_->frame(9), GlCamera{}), default_style()).wall;
  GlView glass(*trial_, 200, 150, GlBackend::kOsmesa, default_style(), options);
  const int glass_walls = count(glass.render_image(trial_->frame(9), GlCamera{}), default_style()).wall;
  EXPECT_LT(glass_walls, opaque_walls / 4);
}

TEST_F(GlViewTest, EglSurfacelessAgreesWithOsmesa) {
  std::unique_ptr<GlView> egl;
  try {
    egl = std::make_unique<GlView>(*trial_, 320, 240, GlBackend::kEgl);
  } catch (const std::runtime_error& e) {
    GTEST_SKIP() << "EGL surfaceless is not available here: " << e.what();
  }
  cairo_surface_t* a = egl->render_image(trial_->frame(9), GlCamera{});
  expect_walls_and_floor(a);
  GlView osmesa(*trial_, 320, 240, GlBackend::kOsmesa);
  cairo_surface_t* b = osmesa.render_image(trial_->frame(9), GlCamera{});
  int differ = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) differ += colour_distance(pixel(a, x, y), pixel(b, x, y)) > 16;
  EXPECT_LT(differ, 320 * 240 / 50) << "EGL renderer " << egl->renderer() << " vs OSMesa " << osmesa.renderer();
}

}  // namespace
}  // namespace explora::render
