// What a packet capture on the loopback interface sees, for the encryption test: every frame for a while
// (AF_PACKET, so it needs CAP_NET_RAW), and how often a double's 8 bytes (little-endian, as CDR sends it)
// appear in them. Prints one JSON line.
//   loopback_sniffer SECONDS VALUE
#include <arpa/inet.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: loopback_sniffer SECONDS VALUE\n");
    return 2;
  }
  const double seconds = std::stod(argv[1]), value = std::stod(argv[2]);
  std::array<unsigned char, sizeof(double)> pattern;
  std::memcpy(pattern.data(), &value, sizeof value);  // x86: little-endian, CDR's order here
  const int fd = socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
  if (fd < 0) {
    std::fprintf(stderr, "loopback_sniffer: socket(AF_PACKET): %s (needs CAP_NET_RAW)\n",
                 std::strerror(errno));
    return 1;
  }
  sockaddr_ll where{};
  where.sll_family = AF_PACKET;
  where.sll_protocol = htons(ETH_P_ALL);
  where.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
  if (where.sll_ifindex == 0 || bind(fd, reinterpret_cast<sockaddr*>(&where), sizeof where) != 0) {
    std::fprintf(stderr, "loopback_sniffer: bind to lo: %s\n", std::strerror(errno));
    return 1;
  }
  std::printf("{\"listening\": true}\n");
  std::fflush(stdout);
  long frames = 0, bytes = 0, found = 0;
  std::vector<unsigned char> buffer(65536);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 50) <= 0) continue;
    const ssize_t n = recv(fd, buffer.data(), buffer.size(), 0);
    if (n <= 0) continue;
    ++frames;
    bytes += n;
    for (auto it = buffer.begin();
         (it = std::search(it, buffer.begin() + n, pattern.begin(), pattern.end())) != buffer.begin() + n;
         ++it)
      ++found;
  }
  close(fd);
  std::printf("{\"frames\": %ld, \"bytes\": %ld, \"found\": %ld}\n", frames, bytes, found);
  return 0;
}
