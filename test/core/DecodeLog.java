// What lcm-spy would show of a log, headless: every event is decoded with
// the class of the project's types jar whose LCM fingerprint its first
// eight bytes carry (lcm-spy finds types the same way). Prints the events
// per channel and type; exits 1 if an event has an unknown fingerprint or
// does not decode.
// usage: java -cp lcm.jar:idra_lcmtypes.jar:DIR DecodeLog TYPES.jar LOG
import java.io.DataInputStream;
import java.io.ByteArrayInputStream;
import java.io.IOException;
import java.util.Enumeration;
import java.util.HashMap;
import java.util.Map;
import java.util.TreeMap;
import java.util.jar.JarEntry;
import java.util.jar.JarFile;
import lcm.logging.Log;

public class DecodeLog {
  public static void main(String[] args) throws Exception {
    if (args.length != 2) {
      System.err.println("usage: DecodeLog TYPES.jar LOG");
      System.exit(2);
    }
    Map<Long, Class<?>> byFingerprint = new HashMap<>();
    try (JarFile jar = new JarFile(args[0])) {
      for (Enumeration<JarEntry> e = jar.entries(); e.hasMoreElements();) {
        String name = e.nextElement().getName();
        if (!name.endsWith(".class")) continue;
        Class<?> c = Class.forName(name.replace('/', '.').replace(".class", ""));
        try {
          byFingerprint.put(c.getField("LCM_FINGERPRINT").getLong(null), c);
        } catch (NoSuchFieldException notAType) {
        }
      }
    }
    Map<String, Integer> counts = new TreeMap<>();
    int bad = 0;
    Log log = new Log(args[1], "r");
    for (;;) {
      Log.Event ev;
      try {
        ev = log.readNext();
      } catch (IOException end) {
        break;
      }
      long fp = ev.data.length >= 8 ? new DataInputStream(new ByteArrayInputStream(ev.data)).readLong() : 0;
      Class<?> c = byFingerprint.get(fp);
      if (c == null) {
        System.err.printf("event %d on %s: unknown fingerprint %016x%n", ev.eventNumber, ev.channel, fp);
        bad++;
        continue;
      }
      try {
        c.getConstructor(byte[].class).newInstance((Object) ev.data);
        counts.merge(ev.channel + " " + c.getSimpleName(), 1, Integer::sum);
      } catch (ReflectiveOperationException e) {
        System.err.printf("event %d on %s does not decode as %s: %s%n", ev.eventNumber, ev.channel, c.getName(), e.getCause());
        bad++;
      }
    }
    log.close();
    int total = 0;
    for (Map.Entry<String, Integer> e : counts.entrySet()) {
      System.out.printf("%s: %d%n", e.getKey(), e.getValue());
      total += e.getValue();
    }
    System.out.printf("%d events decoded, %d failed%n", total, bad);
    System.exit(bad == 0 && total > 0 ? 0 : 1);
  }
}
