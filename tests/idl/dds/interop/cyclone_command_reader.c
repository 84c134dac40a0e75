/* A DDS reader of teleprog/CommandStream built by another vendor: Eclipse Cyclone DDS, with the
 * C types its idlc generates from idl/teleprog.idl at build time. It takes the first stream a
 * writer on the domain publishes and prints what it decoded, one line per fact, numbers with 17
 * significant digits (exact for doubles), for tests/idl/dds/interop_test.cpp to compare:
 *   stream <id> first_seq <n> closes <0|1> retransmission <0|1> commands <count> source <name>
 *   command <seq> op <Op enumerator value>
 *   move p <form> <x> <y> <z> o <form> <x> <y> <z>
 *   force f <form> <coef>*<symbol> ... tau <form> ...
 * Usage: cyclone_command_reader DOMAIN TIMEOUT_S. Exit 0 after one stream, 1 on timeout, 2 on
 * bad arguments or a DDS error. Traffic stays on loopback (run inside scripts/netns-run). */
#include "teleprog.h"

#include <dds/dds.h>

#include <stdio.h>
#include <stdlib.h>

/* Loopback only, discovery by multicast on lo and unicast to 127.0.0.1 (the Fast DDS loopback
 * profile's initial peer). */
static const char* kConfig =
    "<General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
    "<AllowMulticast>spdp</AllowMulticast></General>"
    "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>";

static void print_vector(const char* name, const teleprog_msg_Vector* v) {
  printf(" %s %d %.17g %.17g %.17g", name, (int)v->form, v->xyz[0], v->xyz[1], v->xyz[2]);
}

static void print_force(const char* name, const teleprog_msg_ForceVector* v) {
  printf(" %s %d", name, (int)v->form);
  for (int i = 0; i < 3; ++i) printf(" %.17g*%s", v->xyz[i].coef, v->xyz[i].symbol);
}

static void print_stream(const teleprog_msg_CommandStream* s) {
  printf("stream %llu first_seq %llu closes %d retransmission %d commands %u source %s\n",
         (unsigned long long)s->stream_id, (unsigned long long)s->first_seq, s->closes_stream,
         s->retransmission, s->commands._length, s->header.source);
  for (uint32_t i = 0; i < s->commands._length; ++i) {
    const teleprog_msg_Command* c = &s->commands._buffer[i];
    printf("command %llu op %d\n", (unsigned long long)c->seq, (int)c->args._d);
    if (c->args._d == teleprog_msg_OP_MOVE) {
      printf("move");
      print_vector("p", &c->args._u.move.p);
      print_vector("o", &c->args._u.move.o);
      printf("\n");
    } else if (c->args._d == teleprog_msg_OP_FORCE) {
      printf("force");
      print_force("f", &c->args._u.force.f);
      print_force("tau", &c->args._u.force.tau);
      printf("\n");
    }
  }
}

int main(int argc, char** argv) {
  if (argc != 3) {
    fprintf(stderr, "usage: %s DOMAIN TIMEOUT_S\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const double timeout_s = atof(argv[2]);
  const dds_entity_t dom = dds_create_domain(domain, kConfig);
  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (dom < 0 || participant < 0) {
    fprintf(stderr, "cannot create a participant on domain %d: %s\n", (int)domain,
            dds_strretcode(participant < 0 ? participant : dom));
    return 2;
  }
  const dds_entity_t topic = dds_create_topic(participant, &teleprog_msg_CommandStream_desc,
                                              "teleprog/CommandStream", NULL, NULL);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if (topic < 0 || reader < 0) {
    fprintf(stderr, "cannot create the reader: %s\n", dds_strretcode(topic < 0 ? topic : reader));
    return 2;
  }
  int status = 1;
  void* samples[1] = {NULL};
  dds_sample_info_t info[1];
  const dds_time_t deadline = dds_time() + (dds_time_t)(timeout_s * 1e9);
  while (status == 1 && dds_time() < deadline) {
    const dds_return_t n = dds_take(reader, samples, info, 1, 1);
    if (n < 0) {
      fprintf(stderr, "take failed: %s\n", dds_strretcode(n));
      status = 2;
    } else if (n == 1 && info[0].valid_data) {
      print_stream((const teleprog_msg_CommandStream*)samples[0]);
      status = 0;
    } else {
      dds_sleepfor(DDS_MSECS(10));
    }
    if (n > 0) dds_return_loan(reader, samples, n);
  }
  if (status == 1) fprintf(stderr, "no CommandStream on domain %d within %g s\n", (int)domain, timeout_s);
  fflush(stdout);
  dds_delete(dom);
  return status;
}
