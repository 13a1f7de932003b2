// idra-view: watch IDRA learn. Live on LCM (udpm, ttl=0), or from an LCM
// event log with pause, single step, speed and seek; --headless writes the
// same pictures as PNG frames or a video (for papers and CI). One compose
// function draws both (view_compose.hpp).
#include <getopt.h>
#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <signal.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <mutex>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "lcm_url.h"
#include "view_compose.hpp"
#include "view_config.h"
#include "view_model.h"

namespace {

const char kUsage[] =
    "usage: idra-view [--lcm-url URL | --log LOG] [--robot R.ini --net N.ini [--set S.K=V]...] [--prefix P] [--node N]\n"
    "                 [--at SEQ] [--paused] [--speed X] [--headless --out DIR [--every N] [--video OUT.avi]]\n"
    "  --lcm-url URL   live: the LCM group to watch (default " IDRA_LCM_DEFAULT_URL "; ttl > 0 refused)\n"
    "  --log LOG       an LCM event log (lcm-logger's, idra-run's or merged per-process logs)\n"
    "  --robot, --net  the configuration: channel prefix and the filter the first module reads\n"
    "                  (default: prefix IDRA_, log-polar gray with the library's default geometry)\n"
    "  --node NAME     a placed net: show node NAME's status (<prefix>STATUS_NAME: its modules, whom it\n"
    "                  waits for, when it last heard the other nodes)\n"
    "  --at SEQ        start at the first step >= SEQ (paused with --paused; headless: that frame)\n"
    "  --speed X       log replay speed, x real time (default 1; 0 = as fast as drawing goes)\n"
    "  --headless      no window: write DIR/frame_SEQ.png every N steps (--every, default 100)\n"
    "                  or only at --at SEQ (repeatable), and/or a video (--video, MJPG)\n"
    "keys: space pause, n next step, + / - speed, ] / [ seek 10 s, 0 restart, q or Esc quit\n";

struct Options {
  std::string url = IDRA_LCM_DEFAULT_URL, log, robot, net, prefix = "IDRA_", out, video, node;
  std::vector<const char *> sets;
  std::set<long long> at;
  bool headless = false, paused = false, prefix_given = false;
  long every = 0;
  double speed = 1;
};

int parse(int argc, char **argv, Options &o) {
  static const option longopts[] = {{"lcm-url", required_argument, 0, 'u'}, {"log", required_argument, 0, 'l'},
                                    {"robot", required_argument, 0, 'r'},   {"net", required_argument, 0, 'n'},
                                    {"set", required_argument, 0, 'S'},     {"prefix", required_argument, 0, 'p'},
                                    {"at", required_argument, 0, 'a'},      {"paused", no_argument, 0, 'P'},
                                    {"speed", required_argument, 0, 's'},   {"headless", no_argument, 0, 'H'},
                                    {"out", required_argument, 0, 'o'},     {"every", required_argument, 0, 'e'},
                                    {"video", required_argument, 0, 'v'},   {"help", no_argument, 0, 'h'},
                                    {"node", required_argument, 0, 'N'},
                                    {0, 0, 0, 0}};
  int c;
  char *end;
  while ((c = getopt_long(argc, argv, "", longopts, nullptr)) != -1) {
    switch (c) {
    case 'u': o.url = optarg; break;
    case 'l': o.log = optarg; break;
    case 'r': o.robot = optarg; break;
    case 'n': o.net = optarg; break;
    case 'S': o.sets.push_back(optarg); break;
    case 'p': o.prefix = optarg, o.prefix_given = true; break;
    case 'a': o.at.insert(strtoll(optarg, &end, 10)); if (*end || !*optarg) return fprintf(stderr, "idra-view: --at '%s'\n", optarg), 2; break;
    case 'P': o.paused = true; break;
    case 's': o.speed = strtod(optarg, &end); if (*end || o.speed < 0 || o.speed > 1000) return fprintf(stderr, "idra-view: --speed '%s'\n", optarg), 2; break;
    case 'H': o.headless = true; break;
    case 'o': o.out = optarg; break;
    case 'e': o.every = strtol(optarg, &end, 10); if (*end || o.every < 1) return fprintf(stderr, "idra-view: --every '%s'\n", optarg), 2; break;
    case 'v': o.video = optarg; break;
    case 'N': o.node = optarg; if (o.node.empty() || o.node.size() > 31) return fprintf(stderr, "idra-view: --node '%s'\n", optarg), 2; break;
    case 'h': fputs(kUsage, stdout); exit(0);
    default: fputs(kUsage, stderr); return 2;
    }
  }
  if (optind < argc) return fprintf(stderr, "idra-view: unexpected argument '%s'\n", argv[optind]), 2;
  if (o.robot.empty() != o.net.empty()) return fprintf(stderr, "idra-view: --robot and --net go together\n"), 2;
  if (o.headless && o.out.empty() && o.video.empty()) return fprintf(stderr, "idra-view: --headless needs --out DIR or --video\n"), 2;
  if (!o.headless && (!o.out.empty() || !o.video.empty())) return fprintf(stderr, "idra-view: --out and --video are for --headless\n"), 2;
  if (o.every == 0) o.every = o.at.empty() ? 100 : 0;
  return 0;
}

// Writes the headless outputs: every step to the video, every N-th step and
// each --at step as a PNG. A picture is composed only for a step written.
struct Writer {
  const Options &o;
  cv::VideoWriter video;
  long steps = 0, written = 0;
  bool failed = false;
  explicit Writer(const Options &opt) : o(opt) {}
  void take(const view_model &m, const view::Footer &footer, cv::Mat &canvas) {
    bool png = !o.out.empty() && ((o.every > 0 && steps % o.every == 0) || o.at.count((long long)m.seq));
    steps++;
    if (!png && o.video.empty()) return;
    view::compose(m, footer, canvas);
    if (!o.video.empty()) {
      if (!video.isOpened() && !video.open(o.video, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, canvas.size()))
        failed = true;
      else video.write(canvas);
    }
    if (!png) return;
    char path[1200];
    snprintf(path, sizeof path, "%s/frame_%06lld.png", o.out.c_str(), (long long)m.seq);
    if (!cv::imwrite(path, canvas)) failed = true;
    else written++;
  }
};

// A log's events, readable again from any time stamp.
struct LogReader {
  lcm_eventlog_t *log = nullptr;
  int64_t first = -1;
  explicit LogReader(const std::string &path) { log = lcm_eventlog_create(path.c_str(), "r"); }
  ~LogReader() {
    if (log) lcm_eventlog_destroy(log);
  }
  lcm_eventlog_event_t *next() {
    lcm_eventlog_event_t *e = lcm_eventlog_read_next_event(log);
    if (e && first < 0) first = e->timestamp;
    return e;
  }
  void seek(int64_t t) { lcm_eventlog_seek_to_timestamp(log, t); }
};

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

const char *const kWindow = "idra-view";

// A key of the window, for both modes. Returns false to quit.
struct Keys {
  bool paused = false, step_once = false, restart = false;
  int seek = 0; // seconds of log time to move
  bool handle(int key, view::Footer &f) {
    if (key == 'q' || key == 27) return false;
    if (key == ' ') paused = !paused;
    if (key == 'n' || key == '.') step_once = true, paused = true;
    if (key == '+' || key == '=') f.speed = f.speed > 0 ? std::min(64.0, f.speed * 2) : 1;
    if (key == '-') f.speed = f.speed > 0 ? std::max(1.0 / 16, f.speed / 2) : 1;
    if (key == ']') seek += 10;
    if (key == '[') seek -= 10;
    if (key == '0') restart = true;
    f.paused = paused;
    return cv::getWindowProperty(kWindow, cv::WND_PROP_VISIBLE) >= 1;
  }
};

// --log: the window (keys) or headless. Returns the exit status.
int run_log(const Options &o, view_model &m) {
  LogReader r(o.log);
  if (!r.log) return fprintf(stderr, "idra-view: cannot read %s\n", o.log.c_str()), 1;
  Writer w(o);
  view::Footer footer;
  footer.source = o.log.substr(o.log.find_last_of('/') + 1);
  footer.speed = o.speed;
  footer.paused = o.headless && o.paused; /* so that a headless frame can equal a paused window's picture */
  cv::Mat canvas;
  const bool window = !o.headless;
  bool waiting = !o.at.empty() && window; // the window starts at --at SEQ
  Keys keys;
  if (window) cv::namedWindow(kWindow, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
  double wall0 = 0;
  int64_t log0 = -1, now_ts = 0;
  for (;;) {
    if (window && (keys.paused && !keys.step_once)) {
      if (!keys.handle(cv::waitKey(30), footer)) break;
      if (!keys.paused) log0 = -1;
      if (!keys.restart && !keys.seek) continue;
    }
    if (keys.restart || keys.seek) { // lcm_eventlog_seek_to_timestamp: the log provider cannot seek
      r.seek(keys.restart ? r.first : now_ts + (int64_t)keys.seek * 1000000);
      keys.restart = false, keys.seek = 0, log0 = -1;
    }
    lcm_eventlog_event_t *e = r.next();
    if (!e) { // the end: a window keeps the last step until closed
      if (!window) break;
      keys.paused = true, keys.step_once = false, footer.paused = true;
      view::compose(m, footer, canvas);
      cv::imshow(kWindow, canvas);
      continue;
    }
    now_ts = e->timestamp;
    if (window && !waiting && footer.speed > 0) { // keep to the log's time, at speed x
      if (log0 < 0) log0 = e->timestamp, wall0 = now_s();
      double ahead = (double)(e->timestamp - log0) / 1e6 / footer.speed - (now_s() - wall0);
      if (ahead > 0.5) wall0 -= ahead - 0.5; // a gap in the log is not waited out
      else if (ahead > 0) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
    }
    int step = view_model_event(&m, e->channel, e->data, (size_t)e->datalen);
    lcm_eventlog_free_event(e);
    if (!step) continue;
    if (waiting) {
      if (m.seq < *o.at.begin()) continue;
      waiting = false, keys.paused = o.paused, footer.paused = o.paused;
    }
    if (!window) {
      w.take(m, footer, canvas);
      continue;
    }
    view::compose(m, footer, canvas);
    keys.step_once = false;
    cv::imshow(kWindow, canvas);
    if (!keys.handle(cv::waitKey(1), footer)) break;
  }
  if (!window) {
    if (w.failed) return fprintf(stderr, "idra-view: writing the frames failed\n"), 1;
    printf("idra-view: %ld steps drawn, %ld frames written%s%s%s%s\n", w.steps, w.written, o.out.empty() ? "" : " to ",
           o.out.c_str(), o.video.empty() ? "" : ", video ", o.video.c_str());
  }
  return 0;
}

// Live: LCM's thread fills a bounded queue; the drawing loop empties it.
// Camera frames are the only large messages: at most kFrames of them wait,
// and when drawing falls behind the oldest is dropped and counted. The other
// messages (a few hundred bytes) wait up to kMessages. The robot never
// waits: the viewer sends nothing.
struct Queue {
  struct Event {
    std::string channel;
    std::vector<uint8_t> data;
    bool frame;
  };
  static constexpr size_t kFrames = 8, kMessages = 4096;
  std::mutex mu;
  std::deque<Event> events;
  size_t frames = 0;
  long long dropped = 0;
  void push(const char *channel, const void *data, size_t len) {
    size_t n = strlen(channel);
    bool frame = n >= 6 && !strcmp(channel + n - 6, "CAMERA");
    std::lock_guard<std::mutex> lock(mu);
    if (frame && frames >= kFrames) {
      events.erase(std::find_if(events.begin(), events.end(), [](const Event &e) { return e.frame; }));
      frames--, dropped++;
    } else if (!frame && events.size() - frames >= kMessages) {
      events.erase(std::find_if(events.begin(), events.end(), [](const Event &e) { return !e.frame; }));
      dropped++;
    }
    const uint8_t *b = static_cast<const uint8_t *>(data);
    events.push_back({channel, std::vector<uint8_t>(b, b + len), frame});
    frames += frame;
  }
  std::deque<Event> take() {
    std::lock_guard<std::mutex> lock(mu);
    std::deque<Event> out;
    out.swap(events);
    frames = 0;
    return out;
  }
};

void on_message(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  static_cast<Queue *>(user)->push(channel, rbuf->data, rbuf->data_size);
}

std::atomic<bool> g_stop{false};
void on_stop_signal(int) { g_stop = true; }

int run_live(const Options &o, view_model &m) {
  char why[256];
  if (idra_lcm_url_check(o.url.c_str(), false, why, sizeof why))
    return fprintf(stderr, "idra-view: --lcm-url %s: %s\n", o.url.c_str(), why), 2;
  lcm_t *lcm = lcm_create(o.url.c_str());
  if (!lcm) return fprintf(stderr, "idra-view: lcm_create(%s) failed\n", o.url.c_str()), 1;
  Queue q;
  lcm_subscribe(lcm, ".*", on_message, &q);
  fprintf(stderr, "idra-view: watching %s\n", o.url.c_str());
  std::thread receiver([&] {
    while (!g_stop) lcm_handle_timeout(lcm, 100);
  });
  Writer w(o);
  view::Footer footer;
  footer.source = o.url;
  Keys keys;
  cv::Mat canvas;
  if (!o.headless) cv::namedWindow(kWindow, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
  bool running = true;
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_stop_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  while (running && !g_stop) {
    bool step = false;
    for (auto &e : q.take())
      if (view_model_event(&m, e.channel.c_str(), e.data.data(), e.data.size())) {
        step = true;
        if (o.headless) { // the steps to write are composed as they come
          m.dropped_frames = q.dropped;
          w.take(m, footer, canvas);
        }
      }
    m.dropped_frames = q.dropped;
    if (o.headless) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue; // until SIGINT/SIGTERM
    }
    if (step && !keys.paused) {
      view::compose(m, footer, canvas);
      cv::imshow(kWindow, canvas);
    }
    running = keys.handle(cv::waitKey(30), footer); // at most ~30 pictures a second
  }
  g_stop = true;
  receiver.join();
  lcm_destroy(lcm);
  if (o.headless)
    printf("idra-view: %ld steps drawn, %ld frames written, %lld messages dropped by the viewer\n", w.steps, w.written,
           q.dropped);
  return w.failed ? 1 : 0;
}

} // namespace

int main(int argc, char **argv) {
  Options o;
  if (parse(argc, argv, o)) return 2;
  view_filter_spec spec{};
  spec.kind = IDRA_FILTER_LOGPOLAR_GRAY, spec.defaults = 1;
  char prefix[40];
  snprintf(prefix, sizeof prefix, "%s", o.prefix.c_str());
  if (!o.robot.empty()) {
    if (view_config_load(o.robot.c_str(), o.net.c_str(), o.sets.data(), (int)o.sets.size(), &spec, prefix, sizeof prefix))
      return 2;
    if (o.prefix_given) snprintf(prefix, sizeof prefix, "%s", o.prefix.c_str());
  }
  if (!o.out.empty() && mkdir(o.out.c_str(), 0777) && errno != EEXIST)
    return fprintf(stderr, "idra-view: cannot create %s: %s\n", o.out.c_str(), strerror(errno)), 1;
  static view_model m;
  if (view_model_init(&m, prefix, &spec)) return fprintf(stderr, "idra-view: out of memory\n"), 1;
  if (!o.node.empty()) view_model_watch_node(&m, o.node.c_str());
  int rc = o.log.empty() ? run_live(o, m) : run_log(o, m);
  view_model_free(&m);
  return rc;
}
