// Reading raw images: Bayer mosaics of colour sensors (kernels/image_io.h).
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <thread>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <tiffio.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "kernels/calibration.h"
#include "kernels/errors.h"
#include "kernels/image_io.h"
#include "tests/support/temp_dir.h"

using namespace plensim;
using TempDir = plensim::test::TempDir;

namespace {

// A w x h RGGB mosaic of one flat colour: R on even rows and columns, B on odd ones, G elsewhere.
GreyImage flat_rggb_mosaic(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    GreyImage m(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) m.data[m.index(x, y)] = (y % 2 == 0 && x % 2 == 0) ? r : (y % 2 == 1 && x % 2 == 1) ? b : g;
    return m;
}

// The interior pixels' range (2 px from the border, where demosaicing extrapolates).
std::pair<int, int> interior_range(const GreyImage& img) {
    int lo = 255, hi = 0;
    for (int y = 2; y < img.height - 2; ++y)
        for (int x = 2; x < img.width - 2; ++x) {
            lo = std::min<int>(lo, img.data[img.index(x, y)]);
            hi = std::max<int>(hi, img.data[img.index(x, y)]);
        }
    return {lo, hi};
}

// The interior grey values of a flat R 100, G 200, B 160 RGGB mosaic read with `pattern`.
std::pair<int, int> flat_mosaic_read_as(BayerPattern pattern) {
    const TempDir dir("bayer_" + to_string(pattern), "plensim_image_io_");
    const std::string path = dir / "mosaic.png";
    write_png(path, flat_rggb_mosaic(16, 12, 100, 200, 160));
    return interior_range(read_grey_image(path, pattern));
}

// A one-sample-per-pixel TIFF of `rows` as stored (row 0 first), with the given Orientation tag,
// bits per sample and sample format, written with libtiff (OpenCV's writer sets no orientation).
// `channels` 2 or 4 add an opaque alpha channel; 3 and 4 are RGB with every colour the sample.
void write_tiff(const std::string& path, const std::vector<std::vector<std::uint32_t>>& rows, std::uint16_t orientation,
                std::uint16_t bits = 8, std::uint16_t sample_format = SAMPLEFORMAT_UINT, std::uint16_t channels = 1) {
    TIFF* tif = TIFFOpen(path.c_str(), "w");
    REQUIRE(tif != nullptr);
    const auto width = static_cast<std::uint32_t>(rows.front().size()), height = static_cast<std::uint32_t>(rows.size());
    TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, width);
    TIFFSetField(tif, TIFFTAG_IMAGELENGTH, height);
    TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, bits);
    TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT, sample_format);
    TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, channels);
    TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, channels >= 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK);
    const bool alpha = channels == 2 || channels == 4;
    if (alpha) {
        const std::uint16_t extra = EXTRASAMPLE_UNASSALPHA;
        TIFFSetField(tif, TIFFTAG_EXTRASAMPLES, 1, &extra);
    }
    TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(tif, TIFFTAG_ORIENTATION, orientation);
    TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, height);
    for (std::uint32_t y = 0; y < height; ++y) {
        std::vector<unsigned char> line(width * channels * bits / 8);
        for (std::uint32_t x = 0; x < width; ++x)
            for (std::uint32_t c = 0; c < channels; ++c) {
                const std::uint32_t opaque = bits == 8 ? 255u : 65535u;
                const std::uint32_t v = alpha && c + 1 == channels ? opaque : rows[y][x];
                const std::size_t at = (x * channels + c) * bits / 8;
                if (bits == 8) line[at] = static_cast<unsigned char>(v);
                else std::memcpy(&line[at], &v, bits / 8);   // the host's byte order, which libtiff records
            }
        REQUIRE(TIFFWriteScanline(tif, line.data(), y, 0) == 1);
    }
    TIFFClose(tif);
}

}  // namespace

TEST_CASE("A Bayer mosaic of a flat colour is demosaiced to its BT.601 grey", "[image_io]") {
    // R 100, G 200, B 160: 0.299 x 100 + 0.587 x 200 + 0.114 x 160 = 165.5
    const auto [lo, hi] = flat_mosaic_read_as(BayerPattern::rggb);
    CHECK(lo >= 165);
    CHECK(hi <= 166);
}

TEST_CASE("The Bayer pattern decides which samples are red: the same mosaic read as BGGR has its red and blue swapped", "[image_io]") {
    // Read as BGGR the 100s are blue and the 160s red: 0.299 x 160 + 0.587 x 200 + 0.114 x 100 = 176.6
    const auto [lo, hi] = flat_mosaic_read_as(BayerPattern::bggr);
    CHECK(lo >= 176);
    CHECK(hi <= 177);
}

TEST_CASE("Without a Bayer pattern a one-channel mosaic is read sample by sample", "[image_io]") {
    const TempDir dir("bayer_none", "plensim_image_io_");
    const std::string path = dir / "mosaic.png";
    const GreyImage mosaic = flat_rggb_mosaic(16, 12, 100, 200, 160);
    write_png(path, mosaic);
    CHECK(read_grey_image(path) == mosaic);
}

TEST_CASE("A Bayer pattern on a colour image is an error naming the file and its channels", "[image_io]") {
    const TempDir dir("bayer_colour", "plensim_image_io_");
    const std::string path = dir / "colour.png";
    REQUIRE(cv::imwrite(path, cv::Mat(8, 8, CV_8UC3, cv::Scalar(10, 20, 30))));
    CHECK_THROWS_WITH(read_grey_image(path, BayerPattern::gbrg),
                      Catch::StartsWith(path) && Catch::Contains("(gbrg) needs the sensor's one-channel mosaic; the image has 3 colour channels that differ"));
}

TEST_CASE("A Bayer mosaic stored with an alpha channel is read as the mosaic", "[image_io]") {
    // OpenCV decodes a grey + alpha PNG as BGRA with B = G = R = the grey sample, and writes no
    // two-channel PNG, so the file is written the way it is read back: the mosaic in B, G and R.
    const TempDir dir("bayer_alpha", "plensim_image_io_");
    const std::string plain = dir / "mosaic.png", with_alpha = dir / "mosaic_alpha.png";
    const GreyImage mosaic = flat_rggb_mosaic(16, 12, 100, 200, 160);
    write_png(plain, mosaic);
    const cv::Mat grey(mosaic.height, mosaic.width, CV_8UC1, const_cast<std::uint8_t*>(mosaic.data.data()));
    cv::Mat bgra;
    cv::merge(std::vector<cv::Mat>{grey, grey, grey, cv::Mat(grey.size(), CV_8UC1, cv::Scalar(255))}, bgra);
    REQUIRE(cv::imwrite(with_alpha, bgra));
    CHECK(read_grey_image(with_alpha, BayerPattern::rggb) == read_grey_image(plain, BayerPattern::rggb));
}

TEST_CASE("Bayer pattern names are taken in any case, and another name is an error listing the choices", "[image_io]") {
    CHECK(bayer_pattern_from("RGGB") == BayerPattern::rggb);
    CHECK(bayer_pattern_from("gRbG") == BayerPattern::grbg);
    CHECK(bayer_pattern_from("none") == BayerPattern::none);
    CHECK(to_string(BayerPattern::gbrg) == "gbrg");
    CHECK_THROWS_WITH(bayer_pattern_from("rgbg"), Catch::Contains("unknown Bayer pattern 'rgbg' (expected rggb, bggr, grbg, gbrg or none)"));
}

TEST_CASE("Input readers given a directory say it is a directory, not that the file is malformed", "[image_io]") {
    const TempDir dir("input_dir");
    const std::string d = dir.path.string();
    CHECK_THROWS_WITH(read_grey_image(d), d + ": is a directory, not an image file");
    CHECK_THROWS_WITH(read_pfm(d), d + ": is a directory, not a PFM file");
    CHECK_THROWS_WITH(read_calibration_xml(d), d + ": is a directory, not a calibration file");
    CHECK_THROWS_WITH(read_camera_constants_yaml(d), d + ": is a directory, not a camera constants file");
}

TEST_CASE("A PFM with scale 0 is an error about the scale, not about endianness", "[image_io]") {
    const TempDir dir("pfm_scale");
    const std::string path = (dir.path / "zero.pfm").string();
    write_text_file_atomic(path, std::string("Pf\n1 1\n0\n") + std::string(4, '\0'));
    CHECK_THROWS_WITH(read_pfm(path), path + ": bad PFM scale (expected a non-zero number; negative means little-endian)");
}

TEST_CASE("A PFM with bytes after its samples is an error saying how many", "[image_io]") {
    const TempDir dir("pfm_trailing");
    const std::string path = (dir.path / "long.pfm").string();
    // a 1 x 1 map (4 bytes of samples) followed by 400 bytes more
    write_text_file_atomic(path, std::string("Pf\n1 1\n-1.0\n") + std::string(4 + 400, '\0'));
    CHECK_THROWS_WITH(read_pfm(path), path + ": 400 bytes after the 1 x 1 samples the header gives (another size, or a damaged file)");
}

TEST_CASE("A PFM whose header claims more samples than the file holds is refused before the map is allocated", "[image_io]") {
    // A header of 65536 x 65536 on 80 KB took 16.8 GB and a minute before it said "truncated".
    const TempDir dir("pfm_claims");
    const std::string path = (dir.path / "huge.pfm").string();
    write_text_file_atomic(path, std::string("Pf\n65536 65536\n-1.0\n") + std::string(80000, '\0'));
    CHECK_THROWS_WITH(read_pfm(path), path + ": PFM file is truncated: its header gives 65536 x 65536 samples (17179869184 bytes), "
                                             "the file holds 80000 bytes after it");
    // A header and no samples at all: 0 bytes (the end of the file once made it 13).
    write_text_file_atomic(path, "Pf\n4 4\n-1.0\n");
    CHECK_THROWS_WITH(read_pfm(path), path + ": PFM file is truncated: its header gives 4 x 4 samples (64 bytes), the file holds 0 bytes after it");
}

TEST_CASE("A PFM whose header has Windows line ends reads the same samples", "[image_io]") {
    const TempDir dir("pfm_crlf");
    DepthMap map(2, 1);
    map.data = {1.5f, 2.5f};
    const std::string unix_path = (dir.path / "unix.pfm").string(), crlf_path = (dir.path / "crlf.pfm").string();
    write_pfm(unix_path, map);
    std::string samples(2 * sizeof(float), '\0');
    std::memcpy(samples.data(), map.data.data(), samples.size());
    write_text_file_atomic(crlf_path, "Pf\r\n2 1\r\n-1.0\r\n" + samples);
    CHECK(read_pfm(crlf_path).data == read_pfm(unix_path).data);
}

TEST_CASE("An input that is a device is refused before it is read", "[image_io]") {
    // /dev/zero never ends: read as a calibration or a PFM it would fill the memory.
    CHECK_THROWS_WITH(read_pfm("/dev/zero"), "/dev/zero: is not a regular file (a device or FIFO); the PFM file must be one");
    CHECK_THROWS_WITH(read_calibration_xml("/dev/zero"), Catch::Contains("is not a regular file"));
}

TEST_CASE("An output path that is a device is refused, and one through a symbolic link writes the link's file", "[image_io]") {
    CHECK_THROWS_WITH(write_text_file_atomic("/dev/null", "x"),
                      "/dev/null: is not a regular file (a device, FIFO or socket); write the output to a file");
    const TempDir dir("out_link");
    const std::filesystem::path target = dir.path / "real.txt", link = dir.path / "link.txt";
    write_text_file_atomic(target.string(), "old");
    std::filesystem::create_symlink(target, link);
    write_text_file_atomic(link.string(), "new");
    CHECK(std::filesystem::is_symlink(link));
    std::ifstream in(target);
    std::string text;
    in >> text;
    CHECK(text == "new");
}

TEST_CASE("A 12-bit sensor in 16-bit samples is scaled by its sample bits, not by 16", "[image_io]") {
    const TempDir dir("sample_bits");
    const std::string path = (dir.path / "twelve.png").string();
    cv::Mat m(1, 3, CV_16UC1);
    m.at<std::uint16_t>(0, 0) = 0;
    m.at<std::uint16_t>(0, 1) = 2048;
    m.at<std::uint16_t>(0, 2) = 4095;
    REQUIRE(cv::imwrite(path, m));
    // 255 / 4095 per level: 2048 -> 127.5 -> 128, 4095 -> 255; read as 16 bits 4095 would be 16.
    CHECK(read_grey_image(path, BayerPattern::none, 12).data == std::vector<std::uint8_t>{0, 128, 255});
    CHECK(read_grey_image(path).data == std::vector<std::uint8_t>{0, 8, 16});
}

TEST_CASE("Sample bits given for an 8-bit image are an error", "[image_io]") {
    const TempDir dir("sample_bits8");
    const std::string path = (dir.path / "eight.png").string();
    write_png(path, GreyImage(2, 2));
    CHECK_THROWS_WITH(read_grey_image(path, BayerPattern::none, 12),
                      path + ": sample bits 12 given for an 8-bit image (they describe 16-bit samples)");
}

TEST_CASE("A JPEG cut short is an error saying it is truncated, not an image filled with grey", "[image_io]") {
    const TempDir dir("jpeg_cut");
    const std::string whole = (dir.path / "whole.jpg").string(), cut = (dir.path / "cut.jpg").string();
    cv::Mat noise(64, 64, CV_8UC1);
    cv::randu(noise, 0, 256);
    REQUIRE(cv::imwrite(whole, noise));
    std::ifstream in(whole, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // 60 % of the file ends inside the scan data: libjpeg would only warn and fill the rest with grey.
    write_text_file_atomic(cut, bytes.substr(0, bytes.size() * 6 / 10));
    CHECK(read_grey_image(whole).width == 64);
    CHECK_THROWS_WITH(read_grey_image(cut), cut + ": cannot decode image (truncated JPEG: no end-of-image marker after the scan data)");
}

TEST_CASE("Sample bits smaller than the image's samples are an error naming the largest sample, not saturation", "[image_io]") {
    const TempDir dir("sample_bits_small");
    const std::string path = (dir.path / "sixteen.png").string();
    cv::Mat m(1, 2, CV_16UC1);
    m.at<std::uint16_t>(0, 0) = 100;
    // 4096 needs 13 bits: with 12 it would be clipped to 255 (OpenCV gives a 12-bit TIFF this range, 0..65535).
    m.at<std::uint16_t>(0, 1) = 4096;
    REQUIRE(cv::imwrite(path, m));
    CHECK_THROWS_WITH(read_grey_image(path, BayerPattern::none, 12),
                      path + ": sample bits 12: the largest sample, 4096, does not fit in 12 bits (at most 4095); leave out --sample-bits, "
                             "or give at least 13");
    CHECK(read_grey_image(path, BayerPattern::none, 13).data == std::vector<std::uint8_t>{3, 128});
}

TEST_CASE("Sample bits too few for a TIFF's samples say that a TIFF is read widened to 16 bits", "[image_io]") {
    const TempDir dir("sample_bits_tiff");
    const std::string path = (dir.path / "widened.tif").string();
    // a 12-bit TIFF as OpenCV gives it: its samples scaled to 0..65535
    cv::Mat m(1, 2, CV_16UC1);
    m.at<std::uint16_t>(0, 0) = 100;
    m.at<std::uint16_t>(0, 1) = 53504;
    REQUIRE(cv::imwrite(path, m));
    CHECK_THROWS_WITH(read_grey_image(path, BayerPattern::none, 12),
                      path + ": sample bits 12: the largest sample, 53504, does not fit in 12 bits (at most 4095); leave out --sample-bits, "
                             "or give at least 16 (a TIFF of fewer bits per sample is read widened to 0..65535 and needs no --sample-bits)");
}

TEST_CASE("Sample bits are checked against the colour samples of a 16-bit image, not its alpha channel", "[image_io]") {
    const TempDir dir("sample_bits_alpha");
    const std::string path = (dir.path / "grey_alpha.png").string();
    // A 12-bit sensor's grey samples (up to 3328) with an opaque 16-bit alpha of 65535.
    cv::Mat m(2, 2, CV_16UC4, cv::Scalar(3328, 3328, 3328, 65535));
    REQUIRE(cv::imwrite(path, m));
    ImageSamples samples;
    CHECK(read_grey_image(path, BayerPattern::none, 12, &samples).data == std::vector<std::uint8_t>(4, 207));   // 3328 * 255 / 4095
    CHECK(samples.largest_sample == 3328);
}

TEST_CASE("Sample bits are checked against a Bayer mosaic's samples as stored, not against its demosaiced grey", "[image_io]") {
    const TempDir dir("sample_bits_bayer");
    const std::string path = (dir.path / "mosaic.png").string();
    // A 12-bit sensor's 4 x 4 RGGB mosaic at 1000, but one red sample of 6000 (13 bits): the
    // demosaic averages it with its neighbours' to below 4096, which passed the check unseen.
    cv::Mat m(4, 4, CV_16UC1, cv::Scalar(1000));
    m.at<std::uint16_t>(2, 2) = 6000;
    REQUIRE(cv::imwrite(path, m));
    CHECK_THROWS_WITH(read_grey_image(path, BayerPattern::rggb, 12),
                      path + ": sample bits 12: the largest sample, 6000, does not fit in 12 bits (at most 4095); leave out --sample-bits, "
                             "or give at least 13");
}

namespace {
std::string text_of(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

TEST_CASE("An output set whose second file cannot be written leaves the earlier files as they were", "[image_io]") {
    const TempDir dir("output_set_fail");
    write_text_file_atomic(dir / "a.txt", "earlier run\n");
    {
        OutputFileSet files;
        files.add_text(dir / "a.txt", "this run\n");
        CHECK_THROWS_WITH(files.add_text(dir / "missing/b.txt", "x"), (dir / "missing/b.txt") + ": cannot write file: No such file or directory");
    }   // never committed
    CHECK(text_of(dir / "a.txt") == "earlier run\n");
    // nothing staged is left beside the targets
    CHECK(std::distance(std::filesystem::directory_iterator(dir.path), std::filesystem::directory_iterator()) == 1);
}

TEST_CASE("An output set commits every file at once and removes the stale ones it names", "[image_io]") {
    const TempDir dir("output_set_commit");
    write_text_file_atomic(dir / "old.txt", "from an earlier run\n");
    OutputFileSet files;
    files.add_text(dir / "a.txt", "one\n");
    files.add_text(dir / "b.txt", "two\n");
    files.remove_at_commit(dir / "old.txt");
    CHECK_FALSE(std::filesystem::exists(dir / "a.txt"));   // staged, not yet in place
    files.commit();
    CHECK(text_of(dir / "a.txt") == "one\n");
    CHECK(text_of(dir / "b.txt") == "two\n");
    CHECK_FALSE(std::filesystem::exists(dir / "old.txt"));
    CHECK(std::distance(std::filesystem::directory_iterator(dir.path), std::filesystem::directory_iterator()) == 2);
}

TEST_CASE("An output set whose target has become a directory replaces none of the earlier files", "[image_io]") {
    const TempDir dir("output_set_dir_target");
    write_text_file_atomic(dir / "a.txt", "earlier a\n");
    std::filesystem::create_directories(dir / "b.txt/inside");   // where the run would put b.txt
    {
        OutputFileSet files;
        files.add_text(dir / "a.txt", "this run's a\n");
        files.add_text(dir / "b.txt", "this run's b\n");
        CHECK_THROWS_WITH(files.commit(), (dir / "b.txt") + ": is a directory, not a file the run can replace");
    }
    CHECK(text_of(dir / "a.txt") == "earlier a\n");
    CHECK(std::distance(std::filesystem::directory_iterator(dir.path), std::filesystem::directory_iterator()) == 2);
}

TEST_CASE("An output set whose rename fails part-way puts the files it had renamed back to the earlier ones", "[image_io]") {
    const TempDir dir("output_set_rename_fails");
    write_text_file_atomic(dir / "a.txt", "earlier a\n");
    {
        OutputFileSet files;
        files.add_text(dir / "a.txt", "this run's a\n");
        files.add_text(dir / "b.txt", "this run's b\n");
        // b.txt's staged file vanishes before the commit (as if another process cleaned the
        // directory): a.txt is renamed first, b.txt's rename then fails.
        std::filesystem::remove(partial_output_path(dir / "b.txt"));
        CHECK_THROWS_WITH(files.commit(), Catch::StartsWith((dir / "b.txt") + ": cannot rename temporary file: "));
    }
    CHECK(text_of(dir / "a.txt") == "earlier a\n");
    CHECK_FALSE(std::filesystem::exists(dir / "b.txt"));
    // no staged file and no second name of an earlier file is left beside the targets
    CHECK(std::distance(std::filesystem::directory_iterator(dir.path), std::filesystem::directory_iterator()) == 1);
}

TEST_CASE("An output set whose earlier file can take no second link moves it aside, and puts it back on a failure", "[image_io]") {
    const TempDir dir("output_set_no_link");
    write_text_file_atomic(dir / "a.txt", "earlier a\n");
    write_text_file_atomic(dir / "b.txt", "earlier b\n");
    // ext4 allows 65000 links to a file: fill a.txt's, so that the commit cannot link it (EMLINK),
    // as on a file system without hard links.
    std::filesystem::create_directories(dir / "links");
    bool limit_reached = false;
    for (int i = 0; i < 70000 && !limit_reached; ++i) {
        std::error_code ec;
        std::filesystem::create_hard_link(dir / "a.txt", dir / ("links/" + std::to_string(i)), ec);
        limit_reached = static_cast<bool>(ec);
    }
    if (!limit_reached) {
        WARN("this file system took 70000 links to one file; the moved-aside path is not exercised here");
        return;
    }
    {
        OutputFileSet files;
        files.add_text(dir / "a.txt", "this run's a\n");
        files.add_text(dir / "b.txt", "this run's b\n");
        std::filesystem::remove(partial_output_path(dir / "b.txt"));   // b.txt's rename will fail
        CHECK_THROWS_WITH(files.commit(), Catch::StartsWith((dir / "b.txt") + ": cannot rename temporary file: "));
    }
    CHECK(text_of(dir / "a.txt") == "earlier a\n");
    CHECK(text_of(dir / "b.txt") == "earlier b\n");
    std::filesystem::remove_all(dir / "links");
    CHECK(std::distance(std::filesystem::directory_iterator(dir.path), std::filesystem::directory_iterator()) == 2);
}

TEST_CASE("A depth PNG of a narrow frame is widened to 220 px, room for its legend's two values and label side by side", "[image_io]") {
    const TempDir dir("depth_png_narrow");
    DepthMap narrow(40, 30, 0.0f);
    for (std::size_t i = 0; i < narrow.data.size(); ++i) narrow.data[i] = 2.0f + static_cast<float>(i % 17);
    const std::string path = (dir.path / "narrow.png").string();
    write_depth_png(path, narrow);
    const cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
    CHECK(m.cols == 220);
    CHECK(m.rows == 30 + 28);   // the map, then the 28 px scale bar
    DepthMap wide(512, 4, 3.0f);   // wider than the legend needs: as wide as the map
    write_depth_png(path, wide);
    CHECK(cv::imread(path, cv::IMREAD_UNCHANGED).cols == 512);
}

TEST_CASE("A big-endian PFM (positive scale) reads the same samples as its little-endian twin", "[image_io]") {
    const TempDir dir("pfm_big_endian");
    // 2 x 1 samples 1.5 (0x3FC00000) and -2 (0xC0000000), big-endian bytes, scale +1
    const std::string path = (dir.path / "be.pfm").string();
    {
        std::ofstream out(path, std::ios::binary);
        out << "Pf\n2 1\n1.0\n";
        const unsigned char samples[] = {0x3F, 0xC0, 0x00, 0x00, 0xC0, 0x00, 0x00, 0x00};
        out.write(reinterpret_cast<const char*>(samples), sizeof samples);
    }
    const DepthMap m = read_pfm(path);
    REQUIRE(m.width == 2);
    CHECK(m.at(0, 0) == 1.5f);
    CHECK(m.at(1, 0) == -2.0f);
}

TEST_CASE("A camera constants file with a key it does not hold names the three it does", "[image_io]") {
    const TempDir dir("camera_unknown_key");
    const std::string path = (dir.path / "camera.yaml").string();
    std::ofstream(path) << "focal_length_mm: 100\nname: r5\n";
    CHECK_THROWS_WITH(read_camera_constants_yaml(path),
                      path + ":2: unknown key 'name' (a camera file holds focal_length_mm, mla_to_main_lens_mm, mla_to_sensor_mm)");
}

TEST_CASE("A camera constants file without a key names the line of its mapping", "[image_io]") {
    const TempDir dir("camera_missing_key");
    const std::string path = (dir.path / "camera.yaml").string();
    // The mapping begins on line 2, after the comment.
    std::ofstream(path) << "# R5\nfocal_length_mm: 100\nmla_to_sensor_mm: 1\n";
    CHECK_THROWS_WITH(read_camera_constants_yaml(path), path + ":2: missing key 'mla_to_main_lens_mm'");
}

TEST_CASE("A camera constants file with a key that is no plain name is an error naming its line", "[image_io]") {
    // `[x]: 0.5` was an internal error (yaml-cpp's bad conversion), exit 3.
    const TempDir dir("camera_key_sequence");
    const std::string path = (dir.path / "camera.yaml").string();
    std::ofstream(path) << "focal_length_mm: 100\n[x]: 0.5\n";
    CHECK_THROWS_WITH(read_camera_constants_yaml(path), path + ":2: keys must be plain names");
}

TEST_CASE("A camera constant that is infinite or beyond a kilometre is refused", "[image_io]") {
    // .inf ran with the warning "f_m = inf mm"; 1e308 mm overflowed Eq. 9 into object distances of null.
    const TempDir dir("camera_infinite");
    const std::string path = (dir.path / "camera.yaml").string();
    std::ofstream(path) << "focal_length_mm: .inf\nmla_to_main_lens_mm: 50\nmla_to_sensor_mm: 1\n";
    CHECK_THROWS_WITH(read_camera_constants_yaml(path), path + ":1: key 'focal_length_mm': expected a length in mm from 0.001 to 1e6, got '.inf'");
    std::ofstream(path) << "focal_length_mm: 100\nmla_to_main_lens_mm: 1e308\nmla_to_sensor_mm: 1\n";
    CHECK_THROWS_WITH(read_camera_constants_yaml(path), path + ":2: key 'mla_to_main_lens_mm': expected a length in mm from 0.001 to 1e6, got '1e308'");
}

TEST_CASE("A camera constant without a value is an error at its own line, not the next", "[image_io]") {
    const TempDir dir("camera_empty");
    const std::string path = (dir.path / "camera.yaml").string();
    std::ofstream(path) << "focal_length_mm:\nmla_to_main_lens_mm: 50\nmla_to_sensor_mm: 1\n";
    CHECK_THROWS_WITH(read_camera_constants_yaml(path), path + ":1: key 'focal_length_mm': expected a number");
}

TEST_CASE("A camera constant below a micrometre is refused", "[image_io]") {
    // 1e-300 mm ran without a word, and Eq. 9 underflowed into object distances of 0 mm.
    const TempDir dir("camera_tiny");
    const std::string path = (dir.path / "camera.yaml").string();
    std::ofstream(path) << "focal_length_mm: 100\nmla_to_main_lens_mm: 50\nmla_to_sensor_mm: 1e-300\n";
    CHECK_THROWS_WITH(read_camera_constants_yaml(path), path + ":3: key 'mla_to_sensor_mm': expected a length in mm from 0.001 to 1e6, got '1e-300'");
    std::ofstream(path) << "focal_length_mm: 100\nmla_to_main_lens_mm: 50\nmla_to_sensor_mm: 0.001\n";   // the bound itself is a length
    CHECK(read_camera_constants_yaml(path).mla_to_sensor_mm == 0.001);
}

TEST_CASE("A partial output's file name gives the process it belongs to, with or without an extension after it", "[image_io]") {
    CHECK(partial_output_owner("report.json.partial.4242") == 4242);
    CHECK(partial_output_owner("trace.partial.17.vcd") == 17);   // SystemC adds .vcd to the name it is given
    CHECK(partial_output_owner("report.json") == 0);
    CHECK(partial_output_owner("notes.partial.txt") == 0);
    CHECK(partial_output_owner("x.partial.12abc") == 0);
    CHECK(partial_output_owner("x.partial.0") == 0);
}

TEST_CASE("Committing an output set removes the staged files and earlier copies that ended processes left beside its files", "[image_io]") {
    const TempDir dir("output_set_ended");
    // A child that has exited and been reaped: its pid names no process (a run killed with SIGKILL
    // while it renamed its files left its staged file and its copy of the earlier file).
    const pid_t ended = ::fork();
    if (ended == 0) ::_exit(0);
    REQUIRE(ended > 0);
    REQUIRE(::waitpid(ended, nullptr, 0) == ended);
    const std::string dead = std::to_string(ended), alive = std::to_string(::getppid());
    const std::string staged = dir / ("a.txt.partial." + dead), copy = dir / ("a.txt.partial." + dead + ".earlier");
    const std::string running = dir / ("a.txt.partial." + alive);        // a command still writing a.txt
    const std::string unrelated = dir / ("b.txt.partial." + dead);        // not beside a file this set writes
    for (const std::string& f : {staged, copy, running, unrelated}) write_text_file_atomic(f, "left\n");
    OutputFileSet files;
    files.add_text(dir / "a.txt", "this run\n");
    files.commit();
    CHECK(text_of(dir / "a.txt") == "this run\n");
    CHECK_FALSE(std::filesystem::exists(staged));
    CHECK_FALSE(std::filesystem::exists(copy));
    CHECK(std::filesystem::exists(running));
    CHECK(std::filesystem::exists(unrelated));
}

TEST_CASE("A staged file of a process that has ended but is not reaped yet (a zombie) is removed at commit", "[image_io]") {
    const TempDir dir("output_set_zombie");
    // Exited, not waited for: kill(pid, 0) still succeeds, /proc/<pid>/stat says Z (a sweep's point
    // worker killed with the sweep stays so until init reaps it).
    const pid_t zombie = ::fork();
    if (zombie == 0) ::_exit(0);
    REQUIRE(zombie > 0);
    for (int i = 0; i < 200; ++i) {   // until the child has exited
        std::ifstream stat("/proc/" + std::to_string(zombie) + "/stat");
        const std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
        if (text.find(") Z") != std::string::npos) break;
        ::usleep(5000);
    }
    const std::string staged = dir / ("a.txt.partial." + std::to_string(zombie));
    write_text_file_atomic(staged, "left\n");
    OutputFileSet files;
    files.add_text(dir / "a.txt", "this run\n");
    files.commit();
    CHECK_FALSE(std::filesystem::exists(staged));
    ::waitpid(zombie, nullptr, 0);
}

TEST_CASE("A live process's staged copy of an earlier file is kept at commit, however old its contents", "[image_io]") {
    // A commit sets the earlier file aside as `<name>.partial.<pid>.earlier` by a hard link or a
    // rename, which keeps the earlier file's modification time (an hour ago here) but sets the
    // inode's change time: the process holding the pid, running since before, is its writer.
    const TempDir dir("output_set_live_earlier");
    const pid_t other = ::fork();
    if (other == 0) {
        ::sleep(30);
        ::_exit(0);
    }
    REQUIRE(other > 0);
    const std::string earlier = dir / ("a.txt.partial." + std::to_string(other) + ".earlier");
    write_text_file_atomic(earlier, "the earlier a.txt\n");
    std::filesystem::last_write_time(earlier, std::filesystem::file_time_type::clock::now() - std::chrono::hours(1));
    OutputFileSet files;
    files.add_text(dir / "a.txt", "this run\n");
    files.commit();
    CHECK(std::filesystem::exists(earlier));
    ::kill(other, SIGKILL);
    ::waitpid(other, nullptr, 0);
}

TEST_CASE("A stale path that is a directory fails the commit before anything is replaced", "[image_io]") {
    const TempDir dir("output_set_stale_dir");
    write_text_file_atomic(dir / "a.txt", "earlier run\n");
    std::filesystem::create_directories(dir / "depth.png/inside");   // the user's directory, not an output
    {
        OutputFileSet files;
        files.add_text(dir / "a.txt", "this run\n");
        files.remove_at_commit(dir / "depth.png");
        CHECK_THROWS_WITH(files.commit(), (dir / "depth.png") + ": is a directory where this run would remove an earlier file");
    }
    CHECK(text_of(dir / "a.txt") == "earlier run\n");
    CHECK(std::filesystem::is_directory(dir / "depth.png/inside"));
    CHECK(std::distance(std::filesystem::directory_iterator(dir.path), std::filesystem::directory_iterator()) == 2);
}

TEST_CASE("Files a failed commit cannot put back are named with the name they are kept under", "[image_io]") {
    const TempDir dir("put_files_back");
    write_text_file_atomic(dir / "a.png.aside", "earlier a\n");
    write_text_file_atomic(dir / "b.png.aside", "earlier b\n");
    // b.png's place has been taken by a directory: a file cannot be renamed onto one (EISDIR).
    std::filesystem::create_directories(dir / "b.png/inside");
    const std::string left = put_files_back({{dir / "a.png", dir / "a.png.aside"}, {dir / "b.png", dir / "b.png.aside"}});
    CHECK(text_of(dir / "a.png") == "earlier a\n");
    CHECK(left == " (could not put back the earlier file " + (dir / "b.png") + " as " + (dir / "b.png.aside") +
                      " (" + std::make_error_code(std::errc::is_a_directory).message() + "))");
    CHECK(text_of(dir / "b.png.aside") == "earlier b\n");   // kept, and the message says where
}

TEST_CASE("Files a failed commit puts back leave nothing to name", "[image_io]") {
    const TempDir dir("put_files_back_all");
    write_text_file_atomic(dir / "a.png.aside", "earlier a\n");
    CHECK(put_files_back({{dir / "a.png", dir / "a.png.aside"}}).empty());
    CHECK(text_of(dir / "a.png") == "earlier a\n");
    CHECK_FALSE(std::filesystem::exists(dir / "a.png.aside"));
}

TEST_CASE("A stale file of an output set is removed at commit with nothing left aside", "[image_io]") {
    const TempDir dir("output_set_stale");
    write_text_file_atomic(dir / "old.png", "earlier run\n");
    OutputFileSet files;
    files.add_text(dir / "a.txt", "this run\n");
    files.remove_at_commit(dir / "old.png");
    files.remove_at_commit(dir / "never_written.png");   // absent: nothing to do
    CHECK(std::filesystem::exists(dir / "old.png"));    // until the commit
    files.commit();
    CHECK_FALSE(std::filesystem::exists(dir / "old.png"));
    // only a.txt: no copy of old.png moved aside, no staged file
    CHECK(std::distance(std::filesystem::directory_iterator(dir.path), std::filesystem::directory_iterator()) == 1);
}

namespace {
volatile std::sig_atomic_t g_terms_seen = 0;   // the handler below; a test process of its own (ctest)
extern "C" void count_term(int) { g_terms_seen = g_terms_seen + 1; }
}  // namespace

TEST_CASE("Signals that end a command wait while a SignalsHeld lives, and come when it ends", "[image_io]") {
    struct sigaction action {}, before {};
    action.sa_handler = count_term;
    sigemptyset(&action.sa_mask);
    REQUIRE(sigaction(SIGTERM, &action, &before) == 0);
    {
        const SignalsHeld held;   // what OutputFileSet::commit holds while it renames
        std::raise(SIGTERM);
        CHECK(g_terms_seen == 0);
    }
    CHECK(g_terms_seen == 1);   // raised once the command's handler is back
    sigaction(SIGTERM, &before, nullptr);
}

TEST_CASE("A signal sent to the process while a SignalsHeld lives waits even when another thread takes it", "[image_io]") {
    // A process-directed signal goes to any thread that does not block it (OpenCV keeps worker
    // threads): one is started before the commit, as those are, and sends SIGTERM to the process.
    struct sigaction action {}, before {};
    action.sa_handler = count_term;
    sigemptyset(&action.sa_mask);
    REQUIRE(sigaction(SIGTERM, &action, &before) == 0);
    g_terms_seen = 0;
    std::atomic<bool> go{false}, sent{false};
    std::thread other([&] {
        while (!go) std::this_thread::yield();
        ::kill(::getpid(), SIGTERM);
        sent = true;
    });
    {
        const SignalsHeld held;
        go = true;
        while (!sent) std::this_thread::yield();
        std::this_thread::sleep_for(std::chrono::milliseconds(20));   // any thread may have taken it by now
        CHECK(g_terms_seen == 0);
    }
    other.join();
    CHECK(g_terms_seen == 1);
    sigaction(SIGTERM, &before, nullptr);
}

TEST_CASE("A TIFF is read as its samples are stored, whatever turn or mirror its Orientation tag asks for", "[image_io]") {
    const TempDir dir("tiff_orientation");
    // 5 x 3, every sample different and no symmetry: a turn, mirror or transpose would show.
    const std::vector<std::vector<std::uint32_t>> stored = {{0, 1, 2, 3, 4}, {10, 11, 12, 13, 14}, {20, 21, 22, 23, 24}};
    const std::vector<std::uint8_t> stored_samples = {0, 1, 2, 3, 4, 10, 11, 12, 13, 14, 20, 21, 22, 23, 24};
    for (std::uint16_t orientation = ORIENTATION_TOPLEFT; orientation <= ORIENTATION_LEFTBOT; ++orientation) {
        INFO("Orientation tag " << orientation);
        char name[16];
        std::snprintf(name, sizeof name, "o%u.tif", static_cast<unsigned>(orientation));
        const std::string path = dir / name;
        write_tiff(path, stored, orientation);
        ImageSamples samples;
        const GreyImage img = read_grey_image(path, BayerPattern::none, 0, &samples);
        CHECK(img.width == 5);
        CHECK(img.height == 3);
        CHECK(img.data == stored_samples);
        CHECK(samples.ignored_orientation == orientation);
    }
}

TEST_CASE("A TIFF of 8 or 16 bits, grey or colour, with or without alpha, is read as stored whatever its Orientation tag", "[image_io]") {
    const TempDir dir("tiff_orientation_layouts");
    // 3 x 2, no symmetry; 257 * v scales to exactly v in 8 bits (255 / 65535 = 1 / 257), and a
    // colour pixel of three equal samples is that grey (BT.601 weights sum to 1)
    const std::vector<std::uint8_t> stored = {10, 20, 30, 40, 50, 60};
    for (const std::uint16_t bits : {8, 16})
        for (const std::uint16_t channels : {1, 2, 3, 4})
            for (std::uint16_t orientation = ORIENTATION_TOPLEFT; orientation <= ORIENTATION_LEFTBOT; ++orientation) {
                INFO(bits << "-bit, " << channels << " channels, Orientation tag " << orientation);
                const std::uint32_t k = bits == 8 ? 1 : 257;
                char name[32];
                std::snprintf(name, sizeof name, "b%uc%uo%u.tif", unsigned{bits}, unsigned{channels}, unsigned{orientation});
                const std::string path = dir / name;
                write_tiff(path, {{10 * k, 20 * k, 30 * k}, {40 * k, 50 * k, 60 * k}}, orientation, bits, SAMPLEFORMAT_UINT, channels);
                const GreyImage img = read_grey_image(path);
                CHECK(img.width == 3);
                CHECK(img.height == 2);
                CHECK(img.data == stored);
            }
}

TEST_CASE("A TIFF of 32-bit unsigned samples is an error naming its samples, not a corrupt file", "[image_io]") {
    const TempDir dir("tiff_u32");
    const std::string path = dir / "u32.tif";
    write_tiff(path, {{1, 2}, {3, 4}}, ORIENTATION_TOPLEFT, 32);
    CHECK_THROWS_WITH(read_grey_image(path), path + ": unsupported TIFF samples (32-bit unsigned; need 8 or 16 bit unsigned integer samples)");
}

TEST_CASE("A text input over 64 MiB is refused by its size before it is read", "[image_io]") {
    const TempDir dir("text_too_big");
    const std::string path = dir / "disk.img";
    { std::ofstream(path) << "x"; }
    std::filesystem::resize_file(path, kMaxTextInputBytes + 1);   // sparse: no 64 MiB written
    CHECK_THROWS_WITH(read_text_input(path, "calibration file"),
                      path + ": a calibration file of 64.0 MiB (67108865 bytes): larger than the 64 MiB any calibration file takes (is it the right file?)");
    std::filesystem::resize_file(path, 5);
    CHECK(read_text_input(path, "calibration file") == std::string("x\0\0\0\0", 5));
}

TEST_CASE("An 8-bit tiled TIFF with an Orientation tag is refused: OpenCV turns each tile on its own", "[image_io]") {
    const TempDir dir("tiff_tiled_turned");
    const std::string path = dir / "tiled.tif";
    TIFF* tif = TIFFOpen(path.c_str(), "w");
    REQUIRE(tif != nullptr);
    // 32 x 16 in two 16 x 16 tiles, mirrored left-right (Orientation 2)
    TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, 32);
    TIFFSetField(tif, TIFFTAG_IMAGELENGTH, 16);
    TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 8);
    TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 1);
    TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
    TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(tif, TIFFTAG_ORIENTATION, ORIENTATION_TOPRIGHT);
    TIFFSetField(tif, TIFFTAG_TILEWIDTH, 16);
    TIFFSetField(tif, TIFFTAG_TILELENGTH, 16);
    std::vector<unsigned char> tile(16 * 16);
    for (std::uint32_t x0 = 0; x0 < 32; x0 += 16) {
        for (std::size_t i = 0; i < tile.size(); ++i) tile[i] = static_cast<unsigned char>(x0 + i % 16);
        REQUIRE(TIFFWriteTile(tif, tile.data(), x0, 0, 0, 0) > 0);
    }
    TIFFClose(tif);
    CHECK_THROWS_WITH(read_grey_image(path), path + ": a tiled TIFF with an Orientation tag (2) cannot be read as stored (OpenCV turns "
                                                    "each tile on its own); save it in strips or without the tag");
}

TEST_CASE("A JPEG whose decoder reports corrupt data is an error quoting the decoder, not the image it decoded anyway", "[image_io]") {
    const TempDir dir("jpeg_corrupt");
    const std::string whole = (dir.path / "whole.jpg").string(), bad = (dir.path / "bad.jpg").string();
    cv::Mat noise(64, 64, CV_8UC1);
    cv::randu(noise, 0, 256);
    REQUIRE(cv::imwrite(whole, noise));
    std::ifstream in(whole, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // 64 bytes after the scan data, before the end-of-image marker: libjpeg warns and decodes.
    const std::size_t eoi = bytes.rfind("\xFF\xD9");
    REQUIRE(eoi != std::string::npos);
    bytes.insert(eoi, std::string(64, '\x01'));
    write_text_file_atomic(bad, bytes);
    // (how many of them the decoder counts depends on how far its bit buffer read ahead)
    CHECK_THROWS_WITH(read_grey_image(bad), Catch::Matchers::StartsWith(bad + ": cannot decode image (corrupt JPEG: the decoder says \"Corrupt JPEG data: ") &&
                                                Catch::Matchers::EndsWith(" extraneous bytes before marker 0xd9\")"));
}

TEST_CASE("A TIFF with a strip whose compressed data do not decode is an error, not rows of zeros", "[image_io]") {
    // Two deflate strips of 8 rows; the second's data overwritten with 0xFF, which no zlib stream
    // starts with. OpenCV keeps such rows as zeros and says nothing.
    const TempDir dir("tiff_bad_strip");
    const std::string path = (dir.path / "bad.tif").string();
    {
        TIFF* tif = TIFFOpen(path.c_str(), "w");
        REQUIRE(tif != nullptr);
        TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, 16u);
        TIFFSetField(tif, TIFFTAG_IMAGELENGTH, 16u);
        TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 8);
        TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 1);
        TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
        TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
        TIFFSetField(tif, TIFFTAG_COMPRESSION, COMPRESSION_ADOBE_DEFLATE);
        TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, 8u);
        for (std::uint32_t y = 0; y < 16; ++y) {
            std::vector<unsigned char> line(16);
            for (std::uint32_t x = 0; x < 16; ++x) line[x] = static_cast<unsigned char>(x * 16 + y);
            REQUIRE(TIFFWriteScanline(tif, line.data(), y, 0) == 1);
        }
        TIFFClose(tif);
    }
    CHECK(read_grey_image(path).width == 16);   // as written, it reads
    std::uint64_t offset = 0, length = 0;
    {
        TIFF* tif = TIFFOpen(path.c_str(), "r");
        REQUIRE(tif != nullptr);
        REQUIRE(TIFFNumberOfStrips(tif) == 2u);
        offset = TIFFGetStrileOffset(tif, 1);
        length = TIFFGetStrileByteCount(tif, 1);
        TIFFClose(tif);
    }
    std::fstream file(path, std::ios::binary | std::ios::in | std::ios::out);
    file.seekp(static_cast<std::streamoff>(offset));
    const std::string garbage(static_cast<std::size_t>(length), '\xFF');
    file.write(garbage.data(), static_cast<std::streamsize>(garbage.size()));
    file.close();
    CHECK_THROWS_WITH(read_grey_image(path), path + ": cannot decode image (corrupt TIFF: a strip or tile of its data does not decode)");
}
