// Decodes one encoded nasmc.telemetry_t (fingerprint first, as on the wire)
// with the lcm-gen Java classes of the package's jar and prints its fields,
// one "name value" per line, for test_telemetry_tools to compare.
import java.io.DataInputStream;
import java.io.FileInputStream;
import java.nio.file.Files;
import java.nio.file.Paths;

public class DecodeTelemetry {
    private static void pair(String name, double[] v) {
        for (int i = 0; i < v.length; i++) System.out.println(name + i + " " + v[i]);
    }

    public static void main(String[] args) throws Exception {
        byte[] data = Files.readAllBytes(Paths.get(args[0]));
        // The constructor checks the fingerprint and throws on a mismatch.
        nasmc.telemetry_t m = new nasmc.telemetry_t(data);
        System.out.println("fingerprint " + Long.toHexString(nasmc.telemetry_t.LCM_FINGERPRINT));
        System.out.println("utime " + m.utime);
        System.out.println("sequence " + m.sequence);
        System.out.println("mode " + m.mode);
        System.out.println("status " + m.status);
        System.out.println("controller_steps " + m.controller_steps);
        System.out.println("dropped " + m.dropped);
        System.out.println("step_time " + m.step_time);
        System.out.println("delay_steps " + m.delay_steps);
        System.out.println("reference_rate " + m.reference_rate);
        System.out.println("reference_lag " + m.reference_lag);
        pair("pose", m.pose);
        pair("x", m.x);
        pair("x_ref", m.x_ref);
        pair("S", m.S);
        pair("u", m.u);
        pair("u_delta", m.u_delta);
        pair("Wg", m.Wg);
        pair("max_accel", m.max_accel);
        pair("accel_limit", m.accel_limit);
        for (int i = 0; i < 2; i++) {
            pair("Wf" + i + "_", m.Wf[i]);
            pair("Wdelta" + i + "_", m.Wdelta[i]);
        }
    }
}
