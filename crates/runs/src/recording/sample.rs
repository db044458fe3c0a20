//! One sample's CSV row as a typed message: a Plot panel finds every column by its CSV name.

use mecanum_core::csv;

/// Every column of a CSV row, in [`csv::HEADER`]'s order and under its names (schema `robotsample.RobotSample`,
/// Protobuf). Units as in the CSV: s, m, rad, m/s, rad/s, N; θ̂ in the units of θ.
#[derive(Debug, Clone, Copy, PartialEq, Default, foxglove::Encode)]
#[allow(non_snake_case, missing_docs)]
pub struct RobotSample {
    pub t: f64,
    pub x: f64,
    pub y: f64,
    pub phi: f64,
    pub x_d: f64,
    pub y_d: f64,
    pub phi_d: f64,
    pub v_bx: f64,
    pub v_by: f64,
    pub omega: f64,
    pub u1: f64,
    pub u2: f64,
    pub u3: f64,
    pub u4: f64,
    pub us1: f64,
    pub us2: f64,
    pub us3: f64,
    pub us4: f64,
    pub n1: f64,
    pub n2: f64,
    pub n3: f64,
    pub n4: f64,
    pub theta_hat1: f64,
    pub theta_hat2: f64,
    pub theta_hat3: f64,
    pub theta_hat4: f64,
    pub theta_hat5: f64,
    pub theta_hat6: f64,
    pub theta_hat7: f64,
    pub V: f64,
    pub rho: f64,
    pub info_min: f64,
}

impl RobotSample {
    /// The message of one row of [`csv::row_values`].
    pub fn from_values(v: &[f64; csv::COLUMNS]) -> Self {
        Self {
            t: v[0],
            x: v[1],
            y: v[2],
            phi: v[3],
            x_d: v[4],
            y_d: v[5],
            phi_d: v[6],
            v_bx: v[7],
            v_by: v[8],
            omega: v[9],
            u1: v[10],
            u2: v[11],
            u3: v[12],
            u4: v[13],
            us1: v[14],
            us2: v[15],
            us3: v[16],
            us4: v[17],
            n1: v[18],
            n2: v[19],
            n3: v[20],
            n4: v[21],
            theta_hat1: v[22],
            theta_hat2: v[23],
            theta_hat3: v[24],
            theta_hat4: v[25],
            theta_hat5: v[26],
            theta_hat6: v[27],
            theta_hat7: v[28],
            V: v[29],
            rho: v[30],
            info_min: v[31],
        }
    }

    /// The row back, in [`csv::HEADER`]'s order.
    pub fn values(&self) -> [f64; csv::COLUMNS] {
        [
            self.t,
            self.x,
            self.y,
            self.phi,
            self.x_d,
            self.y_d,
            self.phi_d,
            self.v_bx,
            self.v_by,
            self.omega,
            self.u1,
            self.u2,
            self.u3,
            self.u4,
            self.us1,
            self.us2,
            self.us3,
            self.us4,
            self.n1,
            self.n2,
            self.n3,
            self.n4,
            self.theta_hat1,
            self.theta_hat2,
            self.theta_hat3,
            self.theta_hat4,
            self.theta_hat5,
            self.theta_hat6,
            self.theta_hat7,
            self.V,
            self.rho,
            self.info_min,
        ]
    }
}

/// Decoding, for reading recordings back. The derive writes the fields with tags 1..32 in declaration order
/// (the schema test below checks that order), which is how [`mecanum_core::recording::wire::decode_row`] reads them.
impl foxglove::Decode for RobotSample {
    type Error = prost::DecodeError;

    fn decode(buf: impl foxglove::bytes::Buf) -> Result<Self, Self::Error> {
        Ok(Self::from_values(
            &mecanum_core::recording::wire::decode_row(buf)?,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use foxglove::Encode;
    use foxglove::prost_types::FileDescriptorSet;
    use prost::Message;

    #[test]
    fn the_schema_names_every_csv_column_in_order() {
        let schema = RobotSample::get_schema().expect("a schema");
        assert_eq!(schema.encoding, "protobuf");
        let set = FileDescriptorSet::decode(schema.data.as_ref()).expect("a descriptor set");
        let message = set
            .file
            .iter()
            .flat_map(|f| &f.message_type)
            .find(|m| m.name() == "RobotSample")
            .expect("the message");
        let fields: Vec<&str> = message.field.iter().map(|f| f.name()).collect();
        assert_eq!(fields, csv::column_names().collect::<Vec<_>>());
        let numbers: Vec<i32> = message.field.iter().map(|f| f.number()).collect();
        assert_eq!(numbers, (1..=32).collect::<Vec<_>>());
    }

    #[test]
    fn a_sample_decodes_to_what_was_encoded() {
        let mut values: [f64; csv::COLUMNS] = std::array::from_fn(|i| (i as f64 - 7.25) * 1e-3);
        values[5] = 0.0;
        values[31] = f64::NAN;
        let sample = RobotSample::from_values(&values);
        let mut bytes = Vec::new();
        sample.encode(&mut bytes).expect("encodes");
        let back = <RobotSample as foxglove::Decode>::decode(bytes.as_slice()).expect("decodes");
        let got = back.values();
        for i in 0..csv::COLUMNS {
            assert_eq!(got[i].to_bits(), values[i].to_bits(), "column {i}");
        }
        assert!(<RobotSample as foxglove::Decode>::decode(&bytes[..bytes.len() - 3]).is_err());
    }

    #[test]
    fn values_round_trip_column_by_column() {
        let values: [f64; csv::COLUMNS] = std::array::from_fn(|i| i as f64 + 0.5);
        assert_eq!(RobotSample::from_values(&values).values(), values);
    }
}
