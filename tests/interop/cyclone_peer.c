/* A Cyclone DDS peer of the system, built from the same idl/ with idlc.
 *
 *   cyclone_peer read-status SECONDS        prints the first RobotStatus_ it reads, exits 0 (1 on timeout)
 *   cyclone_peer write-cmd ROBOT SECONDS V  publishes VelocityCommand_ for ROBOT at 10 Hz
 *   cyclone_peer operator-api ROBOT SECONDS  drives the DDS operator API as docs/operator-api.md says:
 *                                            a durable replies reader, then a waypoint, a gain change and a
 *                                            malformed joystick command, each written once; prints every
 *                                            reply; exits 0 when the first two were accepted and the third
 *                                            rejected
 *
 * The domain comes from USAR_DOMAIN. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <math.h>

#include "control.h"
#include "dds/dds.h"
#include "operator.h"

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static dds_entity_t reliable_writer(dds_entity_t participant, const dds_topic_descriptor_t* desc, const char* name) {
  dds_entity_t topic = dds_create_topic(participant, desc, name, NULL, NULL);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 16);
  dds_entity_t w = dds_create_writer(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  return w;
}

/* Waits until a writer has matched a reader (the bridge), up to `seconds`. */
static int wait_matched(dds_entity_t writer, double seconds) {
  const double end = now_s() + seconds;
  while (now_s() < end) {
    dds_publication_matched_status_t st;
    if (dds_get_publication_matched_status(writer, &st) == 0 && st.current_count > 0) return 1;
    dds_sleepfor(DDS_MSECS(50));
  }
  return 0;
}

/* Takes one reply if one is there: prints it, copies its command id, says whether it was accepted. */
static int take_reply(dds_entity_t replies, void** samples, char* id, size_t id_size, int* accepted) {
  dds_sample_info_t infos[1];
  if (dds_take(replies, samples, infos, 1, 1) <= 0 || !infos[0].valid_data) return 0;
  const usar_msgs_msg_dds__CommandReply_* r = samples[0];
  *accepted = r->status == usar_msgs_msg_dds__REPLY_ACCEPTED;
  printf("reply %s: %s%s%s\n", r->command_id, *accepted ? "accepted" : "rejected", *accepted ? "" : ": ",
         *accepted ? "" : r->reason);
  snprintf(id, id_size, "%s", r->command_id);
  return 1;
}

/* Prints what the replies reader saw, for a run that did not get every reply. */
static void report_replies_reader(dds_entity_t replies, int taken) {
  dds_subscription_matched_status_t m;
  dds_sample_lost_status_t lost;
  dds_sample_rejected_status_t rejected;
  dds_requested_incompatible_qos_status_t qos;
  dds_get_subscription_matched_status(replies, &m);
  dds_get_sample_lost_status(replies, &lost);
  dds_get_sample_rejected_status(replies, &rejected);
  dds_get_requested_incompatible_qos_status(replies, &qos);
  fprintf(stderr,
          "replies reader: matched writers %u (total %u), replies taken %d, samples lost %u, rejected %u, "
          "incompatible QoS %u (last policy %d)\n",
          (unsigned)m.current_count, (unsigned)m.total_count, taken, (unsigned)lost.total_count,
          (unsigned)rejected.total_count, (unsigned)qos.total_count, (int)qos.last_policy_id);
}

/* The operator API as docs/operator-api.md tells a client to use it: the replies reader first,
   reliable and transient local (the bridge keeps each operator's latest replies for a reader that
   matches late), then the command writers; one write per command, no probe, no resend. */
static int operator_api(dds_entity_t participant, char* robot, double seconds) {
  dds_entity_t replies_topic =
      dds_create_topic(participant, &usar_msgs_msg_dds__CommandReply__desc, "rt/usar/operator/replies", NULL, NULL);
  dds_qos_t* rq = dds_create_qos();
  dds_qset_reliability(rq, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(rq, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(rq, DDS_HISTORY_KEEP_LAST, 64);
  dds_entity_t replies = dds_create_reader(participant, replies_topic, rq, NULL);
  dds_delete_qos(rq);
  dds_entity_t wp = reliable_writer(participant, &usar_msgs_msg_dds__WaypointCommand__desc, "rt/usar/operator/waypoints");
  dds_entity_t bh = reliable_writer(participant, &usar_msgs_msg_dds__BehaviourCommand__desc, "rt/usar/operator/behaviour");
  dds_entity_t js = reliable_writer(participant, &usar_msgs_msg_dds__JoystickCommand__desc, "rt/usar/operator/joystick");
  if (!wait_matched(wp, seconds) || !wait_matched(bh, seconds) || !wait_matched(js, seconds)) {
    fprintf(stderr, "the bridge's operator readers did not match\n");
    return 1;
  }
  const double end = now_s() + seconds;
  void* samples[1];
  samples[0] = usar_msgs_msg_dds__CommandReply___alloc();
  char id[64];
  int accepted = 0, taken = 0;

  usar_msgs_msg_dds__Point2D_ point = {10.0, 10.0};
  usar_msgs_msg_dds__WaypointCommand_ w;
  memset(&w, 0, sizeof w);
  w.command_id = "cyc-wp-1";
  w.operator_id = "cyclone-operator";
  w.robot_id = robot;
  w.action = usar_msgs_msg_dds__WAYPOINT_ADD;
  w.points._length = w.points._maximum = 1;
  w.points._buffer = &point;
  dds_write(wp, &w);

  usar_msgs_msg_dds__BehaviourCommand_ b;
  memset(&b, 0, sizeof b);
  b.command_id = "cyc-gain-1";
  b.operator_id = "cyclone-operator";
  b.robot_id = robot;
  b.action = usar_msgs_msg_dds__BEHAVIOUR_SET_PARAM;
  b.behaviour = "explore";
  b.schema = "avoid_static_obstacles";
  b.schema_type = "";
  b.param = "gain";
  b.value = 1.5;
  b.document = "";
  dds_write(bh, &b);

  usar_msgs_msg_dds__JoystickCommand_ j;
  memset(&j, 0, sizeof j);
  j.command_id = "cyc-bad-1";
  j.operator_id = "cyclone-operator";
  j.robot_id = robot;
  j.forward = NAN;
  dds_write(js, &j);

  int got_wp = -1, got_gain = -1, got_bad = -1;
  while (now_s() < end && (got_wp < 0 || got_gain < 0 || got_bad < 0)) {
    if (take_reply(replies, samples, id, sizeof id, &accepted)) {
      ++taken;
      if (strcmp(id, "cyc-wp-1") == 0) got_wp = accepted;
      if (strcmp(id, "cyc-gain-1") == 0) got_gain = accepted;
      if (strcmp(id, "cyc-bad-1") == 0) got_bad = accepted;
    } else {
      dds_sleepfor(DDS_MSECS(20));
    }
  }
  usar_msgs_msg_dds__CommandReply__free(samples[0], DDS_FREE_ALL);
  fflush(stdout);
  if (got_wp < 0 || got_gain < 0 || got_bad < 0) report_replies_reader(replies, taken);
  return (got_wp == 1 && got_gain == 1 && got_bad == 0) ? 0 : 1;
}

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: cyclone_peer read-status SECONDS | write-cmd ROBOT SECONDS LINEAR\n");
    return 2;
  }
  const char* env = getenv("USAR_DOMAIN");
  const dds_domainid_t domain = env ? (dds_domainid_t)atoi(env) : 0;
  dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(-participant));
    return 1;
  }
  int rc = 1;
  if (strcmp(argv[1], "read-status") == 0) {
    const double seconds = atof(argv[2]);
    dds_entity_t topic = dds_create_topic(participant, &usar_msgs_msg_dds__RobotStatus__desc, "rt/usar/status", NULL, NULL);
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
    dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
    dds_delete_qos(qos);
    void* samples[1];
    samples[0] = usar_msgs_msg_dds__RobotStatus___alloc();
    dds_sample_info_t infos[1];
    const double deadline = now_s() + seconds;
    while (now_s() < deadline) {
      const dds_return_t n = dds_take(reader, samples, infos, 1, 1);
      if (n > 0 && infos[0].valid_data) {
        const usar_msgs_msg_dds__RobotStatus_* s = samples[0];
        printf("cyclone read status: robot_id=%s tick=%llu pose=(%.3f, %.3f, %.3f) behaviour=%s linear=%.3f\n",
               s->robot_id, (unsigned long long)s->tick, s->pose.x, s->pose.y, s->pose.theta, s->behaviour, s->linear);
        rc = 0;
        break;
      }
      dds_sleepfor(DDS_MSECS(20));
    }
    usar_msgs_msg_dds__RobotStatus__free(samples[0], DDS_FREE_ALL);
    if (rc != 0) fprintf(stderr, "no RobotStatus_ within %.1f s\n", seconds);
  } else if (strcmp(argv[1], "write-cmd") == 0 && argc >= 5) {
    const double seconds = atof(argv[3]);
    dds_entity_t topic =
        dds_create_topic(participant, &usar_msgs_msg_dds__VelocityCommand__desc, "rt/usar/cmd_vel", NULL, NULL);
    dds_qos_t* qos = dds_create_qos();
    /* The command role: reliable, keep last 1; the sim's reader requests a deadline, so offer a shorter one. */
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_deadline(qos, DDS_MSECS(100));
    dds_entity_t writer = dds_create_writer(participant, topic, qos, NULL);
    dds_delete_qos(qos);
    usar_msgs_msg_dds__VelocityCommand_ cmd;
    memset(&cmd, 0, sizeof cmd);
    cmd.robot_id = argv[2];
    cmd.linear = atof(argv[4]);
    const double deadline = now_s() + seconds;
    unsigned long long k = 0;
    while (now_s() < deadline) {
      cmd.tick = k++;
      if (dds_write(writer, &cmd) < 0) fprintf(stderr, "dds_write failed\n");
      dds_sleepfor(DDS_MSECS(100));
    }
    printf("cyclone wrote %llu commands for %s\n", k, argv[2]);
    rc = 0;
  } else if (strcmp(argv[1], "operator-api") == 0 && argc >= 4) {
    rc = operator_api(participant, argv[2], atof(argv[3]));
  } else {
    fprintf(stderr, "unknown mode '%s'\n", argv[1]);
    rc = 2;
  }
  dds_delete(participant);
  return rc;
}
